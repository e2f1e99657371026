<mujoco model="squatjump">
  <!-- Van Soest & Bobbert planar squat jumper: 4 segments (both legs lumped), 6 Hill MTCs.
       Structure only; every published number is applied from leglab.params when leglab loads
       the model (values written here are segment set 1 so that the file compiles on its own).
       Planar in x-z (MuJoCo z is the thesis/VSB y); hinge axes are -y so positive angles are
       counter-clockwise from +x, exactly the VSB angles (VSB §1, docs/sources.md). -->
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.0002" integrator="RK4" gravity="0 0 -9.81">
    <flag contact="disable"/>
  </option>
  <size nuser_actuator="24"/>
  <custom>
    <!-- index tables and passive-law kind for leglab's callbacks (written by leglab.engine.write_layout);
         must be the first numeric -->
    <numeric name="leglab_layout" size="96"/>
  </custom>

  <default>
    <default class="muscle_path">
      <!-- display-only muscle paths: sites on the segments and spatial tendons through them, no forces -->
      <site type="sphere" size="0.008" group="4" rgba="0.55 0.62 0.8 1"/>
      <tendon width="0.011" rgba="0.55 0.62 0.8 1" group="1" limited="false"/>
    </default>
    <default class="squatjump">
      <joint type="hinge" axis="0 -1 0" damping="0" armature="0" limited="true"
             solreflimit="0.002 1" solimplimit="0.99 0.999 0.001"/>
      <geom type="capsule" size="0.03" contype="0" conaffinity="0" group="2" material="bone" density="0"/>
      <site size="0.012" group="3" material="site"/>
      <!-- Hill MTC: states act = [gamma_rel, l_CE]; force from the bias callback (gain 0). -->
      <general dyntype="user" actdim="2" gaintype="fixed" gainprm="0" biastype="user"
               ctrllimited="true" ctrlrange="0 1" actlimited="false"/>
      <default class="toe_slide">
        <joint type="slide" limited="false"/>
      </default>
      <default class="ground">
        <!-- the toe stays on the ground while the vertical reaction pushes: a unilateral limit -->
        <joint type="slide" axis="0 0 1" range="0 10" margin="0.0001"
               solreflimit="0.0005 1" solimplimit="0.9999 0.9999 0.0001"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="foot" childclass="squatjump" pos="0 0 -0.0001">
      <joint name="toe_x" class="toe_slide" axis="1 0 0"/>
      <joint name="toe_z" class="ground"/>
      <joint name="toe" range="0 2.7"/>
      <site name="SOL_path2" class="muscle_path" pos="0.18 -0.07 0.06"/>
      <site name="GAS_path3" class="muscle_path" pos="0.18 -0.07 0.06"/>
      <inertial pos="0.12 0 0" mass="2.4675672" diaginertia="0.02 0.02 0.02"/>
      <geom name="foot" fromto="0 0 0 0.165 0 0" size="0.025"/>
      <site name="toe" pos="0 0 0"/>
      <!-- pos is the offset from the whole-body COM (leglab.mjcf.center_tracking_cameras) -->
      <camera name="side" mode="trackcom" pos="0 -3.6 0.1" xyaxes="1 0 0 0 0 1"/>
      <body name="shank" pos="0.165 0 0">
        <joint name="ankle" range="-2.2 -0.1"/>
        <site name="SOL_path0" class="muscle_path" pos="0.3 -0.07 0.035"/>
        <site name="SOL_path1" class="muscle_path" pos="0.08 -0.07 0.05"/>
        <site name="GAS_path1" class="muscle_path" pos="0.4 -0.07 0.06"/>
        <site name="GAS_path2" class="muscle_path" pos="0.1 -0.07 0.055"/>
        <site name="VAS_path2" class="muscle_path" pos="0.41 -0.07 -0.035"/>
        <site name="RF_path3" class="muscle_path" pos="0.4 -0.07 -0.04"/>
        <site name="HAM_path2" class="muscle_path" pos="0.4 -0.07 0.04"/>
        <inertial pos="0.25971095 0 0" mass="7.0736927" diaginertia="0.135978 0.135978 0.135978"/>
        <geom name="shank" fromto="0 0 0 0.458044 0 0"/>
        <site name="ankle" pos="0 0 0"/>
        <body name="thigh" pos="0.458044 0 0">
          <joint name="knee" range="0.2 2.7"/>
          <site name="GAS_path0" class="muscle_path" pos="0.05 -0.07 0.035"/>
          <site name="VAS_path0" class="muscle_path" pos="0.28 -0.07 -0.045"/>
          <site name="VAS_path1" class="muscle_path" pos="0.03 -0.07 -0.06"/>
          <site name="RF_path1" class="muscle_path" pos="0.3 -0.07 -0.06"/>
          <site name="RF_path2" class="muscle_path" pos="0.03 -0.07 -0.07"/>
          <site name="GLM_path2" class="muscle_path" pos="0.4 -0.07 0.045"/>
          <site name="HAM_path1" class="muscle_path" pos="0.25 -0.07 0.07"/>
          <inertial pos="0.27502793 0 0" mass="16.943962" diaginertia="0.418042 0.418042 0.418042"/>
          <geom name="thigh" fromto="0 0 0 0.48505807 0 0" size="0.04"/>
          <site name="knee" pos="0 0 0"/>
          <body name="hat" pos="0.48505807 0 0">
            <joint name="hip" range="-3.0 -0.1"/>
            <site name="RF_path0" class="muscle_path" pos="0.06 -0.07 -0.07"/>
            <site name="GLM_path0" class="muscle_path" pos="0.1 -0.07 0.09"/>
            <site name="GLM_path1" class="muscle_path" pos="0 -0.07 0.08"/>
            <site name="HAM_path0" class="muscle_path" pos="-0.01 -0.07 0.07"/>
            <inertial pos="0.29216754 0 0" mass="55.76702" diaginertia="3.90151 3.90151 3.90151"/>
            <geom name="hat" fromto="0 0 0 0.5 0 0" size="0.08" material="trunk"/>
            <geom name="head" type="sphere" pos="0.6 0 0" size="0.1" material="trunk"/>
            <site name="hip" pos="0 0 0"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <equality>
    <!-- no sliding of the toe while it is on the ground; leglab deactivates this at take-off -->
    <joint name="toe_fixed_x" joint1="toe_x" polycoef="0 0 0 0 0" solref="0.0005 1" solimp="0.9999 0.9999 0.0001"/>
  </equality>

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
    <!-- Fixed tendons carry the linear terms a1 of the VSB length-angle relation (VSB §3);
         constants a0 and the quadratic terms a2 (SOL, GAS) are applied by the callbacks. -->
    <fixed name="SOL"><joint joint="ankle" coef="-0.062719541"/></fixed>
    <fixed name="GAS"><joint joint="ankle" coef="-0.062719541"/><joint joint="knee" coef="-0.018551168"/></fixed>
    <fixed name="VAS"><joint joint="knee" coef="0.042"/></fixed>
    <fixed name="RF"><joint joint="knee" coef="0.042"/><joint joint="hip" coef="0.035"/></fixed>
    <fixed name="GLM"><joint joint="hip" coef="-0.062"/></fixed>
    <fixed name="HAM"><joint joint="knee" coef="-0.026"/><joint joint="hip" coef="-0.077"/></fixed>
  </tendon>

  <actuator>
    <general name="SOL" class="squatjump" tendon="SOL"/>
    <general name="GAS" class="squatjump" tendon="GAS"/>
    <general name="VAS" class="squatjump" tendon="VAS"/>
    <general name="RF" class="squatjump" tendon="RF"/>
    <general name="GLM" class="squatjump" tendon="GLM"/>
    <general name="HAM" class="squatjump" tendon="HAM"/>
  </actuator>
</mujoco>
