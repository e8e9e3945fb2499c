<?xml version="1.0" encoding="UTF-8"?>
<!DOCTYPE roombot_config PUBLIC "-//Roombots Studio//DTD Roombot Config 1//EN" "roombot_config.dtd">
<!-- The quadruped (configs/quadruped.xml) with the gait the report's second chapter-3
     experiment finds, the frequency open (configs/quadruped-frequency.xml), each evaluation
     the mean of trials="3" starts turned 120 degrees apart: PSO, 20 particles x 50 iterations,
     seed 1 (roombots optimize on that file with trials="3", 62 min on both cores). It walks
     2.79 m in 30 s; from 8 starts turned 45 degrees apart, 2.78 m (2.74 to 2.85 m) at 1 ms /
     40 iterations and 2.69 m at 0.25 ms / 160 (idle joints held by servos). Simulated as this
     file is now, its idle joints rigid: 2.78 m from 8 starts (2.72 to 2.82 m), and 2.75 m at
     0.25 ms / 160. At 0.89 Hz the thorax swings 60 degrees, the hips 17 degrees, 165 degrees
     after it, and the legs 34 degrees about -8 degrees. Found with one start per evaluation,
     the best gait (3.30 m at 0.98 Hz) turned back from some starts, and no time step or solver
     setting agreed on its distance. -->
<roombot_config version="1" name="quadruped-frequency-optimized">
  <module_tree>
    <cpg model="phase">
      <param name="a_r" value="20"/>
      <param name="a_x" value="20"/>
    </cpg>
    <module id="body" name="Body">
      <pose x="0" y="0" z="0.2" roll="-135" pitch="-19.4712206" yaw="45"/>
      <joints j0="60" j1="180" j2="-60"/>
      <neuron_list>
        <neuron id="thorax" joint="1" sign="1" servo_offset="180">
          <param name="amplitude" value="59.98507190780807" open="true" min="0" max="60"/>
          <param name="frequency" value="0.890259502489612" open="true" min="0.05" max="1" share="frequency"/>
          <param name="offset" value="0"/>
        </neuron>
        <neuron id="hip_a" joint="0" sign="1" servo_offset="60">
          <param name="amplitude" value="17.14662252186286" open="true" min="0" max="60" share="hip_amplitude"/>
          <param name="frequency" value="0.890259502489612" open="true" min="0.05" max="1" share="frequency"/>
          <param name="offset" value="0"/>
          <link from="thorax">
            <param name="phase_bias" value="165.43914207145235" open="true" min="-180" max="180" share="hip_thorax_bias"/>
            <param name="weight" value="1"/>
          </link>
        </neuron>
        <neuron id="hip_b" joint="2" sign="-1" servo_offset="-60">
          <param name="amplitude" value="17.14662252186286" open="true" min="0" max="60" share="hip_amplitude"/>
          <param name="frequency" value="0.890259502489612" open="true" min="0.05" max="1" share="frequency"/>
          <param name="offset" value="0"/>
          <link from="thorax">
            <param name="phase_bias" value="165.43914207145235" open="true" min="-180" max="180" share="hip_thorax_bias"/>
            <param name="weight" value="1"/>
          </link>
        </neuron>
      </neuron_list>
      <module id="leg_a" name="Leg on body A-x">
        <connection parent_face="A-x" face="A-y" rotation="270"/>
        <joints j0="0" j1="0" j2="0"/>
        <neuron_list>
          <neuron id="leg_a.j0" joint="0" sign="1" servo_offset="0">
            <param name="amplitude" value="34.29319963433722" open="true" min="0" max="90" share="leg_amplitude"/>
            <param name="frequency" value="0.890259502489612" open="true" min="0.05" max="1" share="frequency"/>
            <param name="leg" value="2"/>
            <param name="offset" value="-7.917278181325827" open="true" min="-90" max="90" share="leg_offset"/>
            <link from="hip_a">
              <param name="phase_bias" value="90"/>
              <param name="weight" value="1"/>
            </link>
          </neuron>
        </neuron_list>
      </module>
      <module id="leg_b" name="Leg on body A+y">
        <connection parent_face="A+y" face="A-y" rotation="270"/>
        <joints j0="0" j1="0" j2="0"/>
        <neuron_list>
          <neuron id="leg_b.j0" joint="0" sign="-1" servo_offset="0">
            <param name="amplitude" value="34.29319963433722" open="true" min="0" max="90" share="leg_amplitude"/>
            <param name="frequency" value="0.890259502489612" open="true" min="0.05" max="1" share="frequency"/>
            <param name="leg" value="3"/>
            <param name="offset" value="-7.917278181325827" open="true" min="-90" max="90" share="leg_offset"/>
            <link from="hip_a">
              <param name="phase_bias" value="-90"/>
              <param name="weight" value="1"/>
            </link>
          </neuron>
        </neuron_list>
      </module>
      <module id="leg_c" name="Leg on body B-y">
        <connection parent_face="B-y" face="A-y" rotation="270"/>
        <joints j0="0" j1="0" j2="0"/>
        <neuron_list>
          <neuron id="leg_c.j0" joint="0" sign="-1" servo_offset="0">
            <param name="amplitude" value="34.29319963433722" open="true" min="0" max="90" share="leg_amplitude"/>
            <param name="frequency" value="0.890259502489612" open="true" min="0.05" max="1" share="frequency"/>
            <param name="leg" value="0"/>
            <param name="offset" value="-7.917278181325827" open="true" min="-90" max="90" share="leg_offset"/>
            <link from="hip_b">
              <param name="phase_bias" value="90"/>
              <param name="weight" value="1"/>
            </link>
          </neuron>
        </neuron_list>
      </module>
      <module id="leg_d" name="Leg on body B+x">
        <connection parent_face="B+x" face="A-y" rotation="270"/>
        <joints j0="0" j1="0" j2="0"/>
        <neuron_list>
          <neuron id="leg_d.j0" joint="0" sign="1" servo_offset="0">
            <param name="amplitude" value="34.29319963433722" open="true" min="0" max="90" share="leg_amplitude"/>
            <param name="frequency" value="0.890259502489612" open="true" min="0.05" max="1" share="frequency"/>
            <param name="leg" value="1"/>
            <param name="offset" value="-7.917278181325827" open="true" min="-90" max="90" share="leg_offset"/>
            <link from="hip_b">
              <param name="phase_bias" value="-90"/>
              <param name="weight" value="1"/>
            </link>
          </neuron>
        </neuron_list>
      </module>
    </module>
  </module_tree>
  <parameter>
    <simulation duration="30" time_step="0.001" control_step="0.01" settle_time="0" gravity="9.81" friction="1" solver="quickstep" solver_iterations="40" idle_joints="rigid" contact_stiffness="100000" contact_damping="750" trials="3"/>
    <servo controller="p" kp="10" ki="0" kd="0" max_speed="2.618" max_torque="5"/>
  </parameter>
  <optimizer algorithm="pso" seed="1" iterations="50">
    <setting name="swarm_size" value="20"/>
  </optimizer>
</roombot_config>
