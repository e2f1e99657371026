<mujoco model="longjump">
  <!-- Thesis ch. V long jumper: stance leg (foot, shank, thigh) and one HATL segment (head, arms,
       trunk, swing leg), six Hill MTCs.  Structure only: segment values (one leg of VSB set 1),
       muscle parameters (thesis ch. V Tab. 1) and the touch-down state are applied by
       leglab.longjump.  The foot's root is the ball of the foot: two slides carry the ball contact
       law (thesis ch. V Eq. 1, in mjcb_passive) and the hinge is the absolute foot angle phi_1, on which
       the heel acts: a heel-pad law in mjcb_passive, or (the thesis's fixation) its upper limit.
       Planar in x-z; hinge axes -y so angles are counter-clockwise from +x (VSB §1). -->
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.0005" integrator="RK4" gravity="0 0 -9.81">
    <flag contact="disable"/>
  </option>
  <size nuser_actuator="24"/>
  <custom>
    <!-- index tables and passive-law kind for leglab's callbacks (written by leglab.engine.write_layout);
         must be the first numeric -->
    <numeric name="leglab_layout" size="96"/>
    <!-- d_X, d_Y (N/m^3), exponent of |dy| in F_Y, velocity unit (m/s), exponent of |dy| in F_X,
         horizontal damping time (s), friction coefficient (< 0: unbounded): thesis ch. V Eq. 1a,b as used
         by leglab (leglab.params.BALL_CONTACT) -->
    <numeric name="ball_contact" data="5e6 1e7 3 1 1 0.004 -1"/>
    <!-- heel pad: on (1) / off (0, the heel is then the foot-angle limit), d_H (N/m^n), n, velocity unit
         (m/s), lever behind the ball (m), sole angle beta (rad) (leglab.params.HEEL_PAD) -->
    <numeric name="heel_pad" data="0 2e9 3 1 0.2 0.45002"/>
  </custom>

  <default>
    <default class="muscle_path">
      <!-- display-only muscle paths: sites on the segments and spatial tendons through them, no forces -->
      <site type="sphere" size="0.008" group="4" rgba="0.55 0.62 0.8 1"/>
      <tendon width="0.011" rgba="0.55 0.62 0.8 1" group="1" limited="false"/>
    </default>
    <default class="longjump">
      <joint type="hinge" axis="0 -1 0" damping="0" armature="0" limited="true"
             solreflimit="0.0004 1" solimplimit="0.999 0.9999 0.001"/>
      <geom type="capsule" size="0.03" contype="0" conaffinity="0" group="2" material="bone" density="0"/>
      <site size="0.015" group="3" material="site"/>
      <general dyntype="user" actdim="2" gaintype="fixed" gainprm="0" biastype="user"
               ctrllimited="true" ctrlrange="0 1" actlimited="false"/>
      <default class="free_slide">
        <joint type="slide" limited="false"/>
      </default>
      <default class="wobble">
        <!-- soft-tissue mass on two slides relative to its segment (wobbling=True only) -->
        <joint type="slide" limited="false"/>
        <geom type="ellipsoid" material="muscle" rgba="0.75 0.2 0.2 0.45" group="2"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="foot" childclass="longjump">
      <joint name="ball_x" class="free_slide" axis="1 0 0"/>
      <joint name="ball_z" class="free_slide" axis="0 0 1"/>
      <joint name="ball" range="0 2.7"/>
      <site name="SOL_path2" class="muscle_path" pos="0.18 -0.07 0.06"/>
      <site name="GAS_path3" class="muscle_path" pos="0.18 -0.07 0.06"/>
      <inertial pos="0.12 0 0" mass="1.2" diaginertia="0.01 0.01 0.01"/>
      <geom name="foot" fromto="0 0 0 0.165 0 0" size="0.025"/>
      <geom name="heel" fromto="0.165 0 0 0.155 0 -0.07" size="0.022"/>
      <site name="ball" pos="0 0 0"/>
      <!-- pos is the offset from the whole-body COM (leglab.mjcf.center_tracking_cameras) -->
      <camera name="side" mode="trackcom" pos="0 -4.2 -0.1" xyaxes="1 0 0 0 0 1"/>
      <body name="shank" pos="0.165 0 0">
        <joint name="ankle" range="-2.2 -0.1"/>
        <site name="SOL_path0" class="muscle_path" pos="0.3 -0.07 0.035"/>
        <site name="SOL_path1" class="muscle_path" pos="0.08 -0.07 0.05"/>
        <site name="GAS_path1" class="muscle_path" pos="0.4 -0.07 0.06"/>
        <site name="GAS_path2" class="muscle_path" pos="0.1 -0.07 0.055"/>
        <site name="VAS_path2" class="muscle_path" pos="0.41 -0.07 -0.035"/>
        <site name="RF_path3" class="muscle_path" pos="0.4 -0.07 -0.04"/>
        <site name="HAM_path2" class="muscle_path" pos="0.4 -0.07 0.04"/>
        <inertial pos="0.26 0 0" mass="3.5" diaginertia="0.068 0.068 0.068"/>
        <geom name="shank" fromto="0 0 0 0.458 0 0"/>
        <body name="thigh" pos="0.458 0 0">
          <joint name="knee" range="0 2.7"/>
          <site name="GAS_path0" class="muscle_path" pos="0.05 -0.07 0.035"/>
          <site name="VAS_path0" class="muscle_path" pos="0.28 -0.07 -0.045"/>
          <site name="VAS_path1" class="muscle_path" pos="0.03 -0.07 -0.06"/>
          <site name="RF_path1" class="muscle_path" pos="0.3 -0.07 -0.06"/>
          <site name="RF_path2" class="muscle_path" pos="0.03 -0.07 -0.07"/>
          <site name="GLM_path2" class="muscle_path" pos="0.4 -0.07 0.045"/>
          <site name="HAM_path1" class="muscle_path" pos="0.25 -0.07 0.07"/>
          <inertial pos="0.275 0 0" mass="8.5" diaginertia="0.209 0.209 0.209"/>
          <geom name="thigh" fromto="0 0 0 0.485 0 0" size="0.045"/>
          <body name="hatl" pos="0.485 0 0">
            <joint name="hip" range="-3.0 0.35"/>
            <site name="RF_path0" class="muscle_path" pos="0.06 -0.07 -0.07"/>
            <site name="GLM_path0" class="muscle_path" pos="0.1 -0.07 0.09"/>
            <site name="GLM_path1" class="muscle_path" pos="0 -0.07 0.08"/>
            <site name="HAM_path0" class="muscle_path" pos="-0.01 -0.07 0.07"/>
            <inertial pos="0.292 0 0" mass="69" diaginertia="4.8 4.8 4.8"/>
            <geom name="hatl" fromto="0 0 0 0.5 0 0" size="0.09" material="trunk"/>
            <geom name="head" type="sphere" pos="0.62 0 0" size="0.1" material="trunk"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <tendon>
    <!-- display only: each MTC drawn along a path through sites on its segments (class muscle_path), so MuJoCo's
         viewer, dm_control renders and leglab's videos show the muscles.  The mechanics do not use these paths:
         the MTC length and moment arms are the VSB length-angle relations (VSB §3: the fixed tendons below carry
         a1, leglab's callbacks a0 and a2).  No actuator acts on them; leglab colours them by activation. -->
    <spatial name="SOL_path" class="muscle_path"><site site="SOL_path0"/><site site="SOL_path1"/><site site="SOL_path2"/></spatial>
    <spatial name="GAS_path" class="muscle_path"><site site="GAS_path0"/><site site="GAS_path1"/><site site="GAS_path2"/><site site="GAS_path3"/></spatial>
    <spatial name="VAS_path" class="muscle_path"><site site="VAS_path0"/><site site="VAS_path1"/><site site="VAS_path2"/></spatial>
    <spatial name="RF_path" class="muscle_path"><site site="RF_path0"/><site site="RF_path1"/><site site="RF_path2"/><site site="RF_path3"/></spatial>
    <spatial name="GLM_path" class="muscle_path"><site site="GLM_path0"/><site site="GLM_path1"/><site site="GLM_path2"/></spatial>
    <spatial name="HAM_path" class="muscle_path"><site site="HAM_path0"/><site site="HAM_path1"/><site site="HAM_path2"/></spatial>
    <!-- linear terms a1 of the VSB length-angle relation (VSB §3); a0 and a2 are applied by leglab -->
    <fixed name="SOL"><joint joint="ankle" coef="-0.062719541"/></fixed>
    <fixed name="GAS"><joint joint="ankle" coef="-0.062719541"/><joint joint="knee" coef="-0.018551168"/></fixed>
    <fixed name="VAS"><joint joint="knee" coef="0.042"/></fixed>
    <fixed name="RF"><joint joint="knee" coef="0.042"/><joint joint="hip" coef="0.035"/></fixed>
    <fixed name="GLM"><joint joint="hip" coef="-0.062"/></fixed>
    <fixed name="HAM"><joint joint="knee" coef="-0.026"/><joint joint="hip" coef="-0.077"/></fixed>
  </tendon>

  <actuator>
    <general name="SOL" class="longjump" tendon="SOL"/>
    <general name="GAS" class="longjump" tendon="GAS"/>
    <general name="VAS" class="longjump" tendon="VAS"/>
    <general name="RF" class="longjump" tendon="RF"/>
    <general name="GLM" class="longjump" tendon="GLM"/>
    <general name="HAM" class="longjump" tendon="HAM"/>
    <!-- not a muscle: its one state is the ground anchor of the friction-limited ball contact (leglab.contact);
         no force (gain 0, no bias), no transmission (gear 0); leglab's act_dyn callback integrates it -->
    <general name="ball_anchor" class="longjump" joint="ball_x" gear="0 0 0 0 0 0" actdim="1" biastype="none"
             ctrllimited="false"/>
  </actuator>
</mujoco>
