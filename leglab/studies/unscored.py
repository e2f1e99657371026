"""Thesis statements the scorecard does not score, each with the reason (``leglab reproduce`` lists them).

Rows: (section key, where in the thesis, the statement in short, why it is not scored)."""
from __future__ import annotations

_EXP = "experimental data (the 30 jumps of ch. II/V, force plates, video) are not in the repository"
_NOTMODEL = "a statement about the experiment, not about a model"

NOT_SCORED = (
    ("ch2", "Results, Fig. 3", "the measured dynamic leg stiffness peaks in the passive phase and stays constant up to "
     "the last 30 ms", _EXP),
    ("ch2", "Tab. 1", "model means of k, ε, λ, μ, log d2, v2, α_v2 (fits to the 30 jumps) and their SDs",
     "they are fits to the measured force curves; leglab uses them as inputs (fitting needs the data: " + _EXP + ")"),
    ("ch2", "Results", "the distal mass sits at about 25 % of the leg length and is about 27 % of the body mass",
     "these are the Tab. 1 inputs λ = 0.252, μ = 0.269 (calibrated by the thesis's fit, not predicted)"),
    ("ch2", "Methods", "30 long jumps of 5.49 ± 0.86 m (SD)", _NOTMODEL + " (the sample's spread is no tolerance "
     "on a model value; leglab's Tab. 1-mean two-mass jump is in docs/discussion.md)"),
    ("ch2", "Results", "leg lengthening results on average in a more compliant spring and thus in longer contact times",
     "the lower stiffness is the lengthening model's fit to the 30 measured jumps (Tab. 1), which needs the data: "
     + _EXP + "; at one stiffness leglab's lengthening model's contact is longer (docs/results.md, Fig. 6A)"),
    ("ch2", "Fig. 8B", "during heel strike the measured GRF points more steeply than the model's", _EXP),
    ("ch2", "Fig. 8C", "model and measured c.g. positions", _EXP),
    ("ch2", "Results", "the predicted initial velocity of the distal mass is similar to the video-graphic leg "
     "velocity (Tab. 1)", _EXP),
    ("ch2", "Fig. 5 caption", "jumpers with x_JUMP < 5 m and > 6 m placed by angle of attack and stiffness", _EXP),
    ("ch2", "Discussion", "running leg stiffness 12–15 kN/m, leg shortening 14 cm (Farley and González)",
     "literature values for running, no model output"),
    ("ch3", "Discussion", "the effective human foot length varies between 8 and 20 cm", "anatomy, no model output"),
    ("ch4", "Results, Fig. 2A", "the measured force curve starts 10 ms earlier than the simulated one", _EXP),
    ("ch4", "Results", "measured take-off angle 21° for the 6.9 m jump", _EXP),
    ("ch4", "Discussion", "the predicted angle of attack agrees with the experiment within about 5°", _EXP),
    ("ch4", "Shortcomings", "the model jumps 9 % shorter and 7° flatter than measured",
     "the 6.3 m is calibrated (the moment arm) and the 6.9 m / 21° are measured: " + _EXP),
    ("ch4", "Fig. 8", "the chosen angle of attack against distance in 30 jumps", _EXP),
    ("ch5", "Results", "measured distances 3.78–6.90 m, contact times 120–176 ms, knee angle ≈ 160° and angle of "
     "attack ≈ 61° at touch-down", _NOTMODEL + "; leglab's touch-down is identified from the thesis's own jump "
     "(docs/identification.json)"),
    ("ch5", "Results, Fig. 3", "measured k_ACT = 16.6 ± 3.0 kN/m, STV = 6.6 ± 3.7 %, leg lengthening 12.6 %", _EXP),
    ("ch5", "Results", "the predicted segment kinematics is similar to the experiment (Fig. 1)", _EXP),
    ("ch5", "Results", "the contact time is about 17 % shorter than in the experiment", "compares with the "
     "measured 139 ms, which is not in the repository (leglab's contact time is scored against the 115 ms)"),
    ("ch5", "Discussion", "Stefanyshyn and Nigg: knee torque peak at 0.45–0.5 t_C, ankle at 0.5–0.6 t_C",
     "literature values; leglab's muscle peak times are scored against the thesis's 0.43 / 0.47 t_C"),
    ("ch5", "Discussion", "favourable for a symmetric VAS force: (2) a width of about 0.5, (4) N_ECC about 1.5 or higher, "
     "(6) G adapted to v_MAX (here 2.44), v_MAX here 12.7", "inputs (VSB's muscle constants: width 0.56, N_ECC = f_asym "
     "1.5, G = 1 / A_REL = 2.44, v_MAX = B_REL / A_REL = 12.7 ℓ_CE,OPT/s); the outcomes (1), (3) and (5) are scored "
     "(ℓ_CE / ℓ_CE,OPT, q at midstance, the shortening speed at take-off)"),
    ("ch5", "General Discussion", "the subjects used about the same angle of attack independent of distance (3.8 - 6.9 m) "
     "and speed (6.5 - 9.1 m/s)", _EXP + " (the model's about 65° for 6 - 12 m/s is scored in ch. IV)"),
)
