"""Regenerate tests/data/longjump_reference.json (leglab's own GRF regression values for the default jump)."""
from leglab import analysis
from leglab.jumpers import longjump
from leglab.util import io

if __name__ == "__main__":
    r = longjump.simulate()
    s = analysis.summary(r)
    ref = {k: s[k] for k in ("passive_peak_N", "passive_peak_time_s", "active_peak_N", "active_peak_time_s",
                             "contact_time_s")}
    ref["distance_m"] = r.distance
    io.write_json("tests/data/longjump_reference.json", ref)
    print(ref)
