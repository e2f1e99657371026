<mujoco model="longjump task">
  <!-- Scene of the dm_control domain leglab.tasks.longjump: the thesis ch. V long jumper (the one model
       file, $MODELS/longjump/longjump.xml) on a runway with take-off board and landing pit.
       $MODELS is replaced by leglab's MJCF directory when the task loads (leglab.tasks.base.task_spec). -->
  <include file="$MODELS/common/visual.xml"/>
  <include file="$MODELS/longjump/longjump.xml"/>
  <statistic center="0 0 0.8" extent="2"/>
  <worldbody>
    <light name="sun" pos="0 -3 5" dir="0 0.5 -1" directional="true" diffuse="0.6 0.6 0.6"/>
    <geom name="runway" type="plane" pos="0 0 0" size="14 10 0.05" material="ground" contype="0" conaffinity="0"/>
    <geom name="board" type="box" pos="0 0 0.0005" size="0.1 0.6 0.0005" rgba="0.95 0.95 0.95 1" contype="0" conaffinity="0"/>
    <geom name="pit" type="box" pos="5.5 0 0.0004" size="4.5 1.4 0.0004" rgba="0.86 0.78 0.55 1" contype="0" conaffinity="0"/>
    <!-- overview: the take-off board (x = 0) to the first metres of flight, ground filling the lower half -->
    <camera name="overview" pos="1.2 -6.0 1.6" xyaxes="1 0 0 0 0.2 1"/>
  </worldbody>
</mujoco>
