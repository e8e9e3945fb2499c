<?xml version="1.0" encoding="UTF-8"?>
<!DOCTYPE roombot_config PUBLIC "-//Roombots Studio//DTD Roombot Config 1//EN" "roombot_config.dtd">
<!-- The quadruped of the report (chapter 3): a body module with four leg modules. Hips (body
     J0, J2) at +60/-60 degrees and thorax (body J1) at 180 degrees give the most symmetric
     posture. The 7-neuron phase-oscillator CPG (report Fig. 3.2) drives the hips, the thorax
     and one joint per leg at 0.25 Hz; open parameters: leg amplitude and offset (shared by the
     four legs), hip amplitude (shared), thorax amplitude, hip-thorax phase bias. The legs are
     coupled to the hips and to each other with fixed phase biases (a and c together, b and d
     half a period later), so they trot whatever amplitudes the optimizer sets. It is simulated
     at 1 ms / 40 iterations with its 8 idle joints (no neuron drives them) rigid, 1.8 times
     faster than with servo-held idle joints; there the chapter-3 gaits walk within 2.6% of
     0.25 ms / 160 (docs/simulation.md, "Model and settings"). -->
<roombot_config version="1" name="quadruped">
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
          <param name="amplitude" value="20" open="true" min="0" max="60"/>
          <param name="frequency" value="0.25"/>
          <param name="offset" value="0"/>
        </neuron>
        <neuron id="hip_a" joint="0" sign="1" servo_offset="60">
          <param name="amplitude" value="20" open="true" min="0" max="60" share="hip_amplitude"/>
          <param name="frequency" value="0.25"/>
          <param name="offset" value="0"/>
          <link from="thorax">
            <param name="phase_bias" value="90" open="true" min="-180" max="180" share="hip_thorax_bias"/>
            <param name="weight" value="1"/>
          </link>
        </neuron>
        <neuron id="hip_b" joint="2" sign="-1" servo_offset="-60">
          <param name="amplitude" value="20" open="true" min="0" max="60" share="hip_amplitude"/>
          <param name="frequency" value="0.25"/>
          <param name="offset" value="0"/>
          <link from="thorax">
            <param name="phase_bias" value="90" open="true" min="-180" max="180" share="hip_thorax_bias"/>
            <param name="weight" value="1"/>
          </link>
        </neuron>
      </neuron_list>
      <module id="leg_a" name="Leg on body A-x">
        <connection parent_face="A-x" face="A-y" rotation="270"/>
        <joints j0="0" j1="0" j2="0"/>
        <neuron_list>
          <neuron id="leg_a.j0" joint="0" sign="1" servo_offset="0">
            <param name="amplitude" value="30" open="true" min="0" max="90" share="leg_amplitude"/>
            <param name="frequency" value="0.25"/>
            <param name="leg" value="2"/>
            <param name="offset" value="0" open="true" min="-90" max="90" share="leg_offset"/>
            <link from="hip_a">
              <param name="phase_bias" value="90"/>
              <param name="weight" value="1"/>
            </link>
            <link from="leg_b.j0">
              <param name="phase_bias" value="180"/>
              <param name="weight" value="1"/>
            </link>
            <link from="leg_c.j0">
              <param name="phase_bias" value="0"/>
              <param name="weight" value="1"/>
            </link>
            <link from="leg_d.j0">
              <param name="phase_bias" value="180"/>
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
            <param name="amplitude" value="30" open="true" min="0" max="90" share="leg_amplitude"/>
            <param name="frequency" value="0.25"/>
            <param name="leg" value="3"/>
            <param name="offset" value="0" open="true" min="-90" max="90" share="leg_offset"/>
            <link from="hip_a">
              <param name="phase_bias" value="-90"/>
              <param name="weight" value="1"/>
            </link>
            <link from="leg_a.j0">
              <param name="phase_bias" value="180"/>
              <param name="weight" value="1"/>
            </link>
            <link from="leg_c.j0">
              <param name="phase_bias" value="180"/>
              <param name="weight" value="1"/>
            </link>
            <link from="leg_d.j0">
              <param name="phase_bias" value="0"/>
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
            <param name="amplitude" value="30" open="true" min="0" max="90" share="leg_amplitude"/>
            <param name="frequency" value="0.25"/>
            <param name="leg" value="0"/>
            <param name="offset" value="0" open="true" min="-90" max="90" share="leg_offset"/>
            <link from="hip_b">
              <param name="phase_bias" value="90"/>
              <param name="weight" value="1"/>
            </link>
            <link from="leg_a.j0">
              <param name="phase_bias" value="0"/>
              <param name="weight" value="1"/>
            </link>
            <link from="leg_b.j0">
              <param name="phase_bias" value="180"/>
              <param name="weight" value="1"/>
            </link>
            <link from="leg_d.j0">
              <param name="phase_bias" value="180"/>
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
            <param name="amplitude" value="30" open="true" min="0" max="90" share="leg_amplitude"/>
            <param name="frequency" value="0.25"/>
            <param name="leg" value="1"/>
            <param name="offset" value="0" open="true" min="-90" max="90" share="leg_offset"/>
            <link from="hip_b">
              <param name="phase_bias" value="-90"/>
              <param name="weight" value="1"/>
            </link>
            <link from="leg_a.j0">
              <param name="phase_bias" value="180"/>
              <param name="weight" value="1"/>
            </link>
            <link from="leg_b.j0">
              <param name="phase_bias" value="0"/>
              <param name="weight" value="1"/>
            </link>
            <link from="leg_c.j0">
              <param name="phase_bias" value="180"/>
              <param name="weight" value="1"/>
            </link>
          </neuron>
        </neuron_list>
      </module>
    </module>
  </module_tree>
  <parameter>
    <simulation duration="30" time_step="0.001" control_step="0.01" settle_time="0" gravity="9.81" friction="1" solver="quickstep" solver_iterations="40" idle_joints="rigid" contact_stiffness="100000" contact_damping="750" trials="1"/>
    <servo controller="p" kp="10" ki="0" kd="0" max_speed="2.618" max_torque="5"/>
  </parameter>
  <optimizer algorithm="pso" seed="1" iterations="50">
    <setting name="swarm_size" value="20"/>
  </optimizer>
</roombot_config>
