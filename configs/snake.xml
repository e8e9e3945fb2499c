<?xml version="1.0" encoding="UTF-8"?>
<!DOCTYPE roombot_config PUBLIC "-//Roombots Studio//DTD Roombot Config 1//EN" "roombot_config.dtd">
<!-- A snake of five modules joined end to end (B+x to A-x), every other one turned by 90
     degrees. Outer joints (J0, J2) carry a travelling wave: a chain of neurons with one shared
     phase bias; open parameters: amplitude, frequency and the inter-neuron phase bias, all
     shared. -->
<roombot_config version="1" name="snake">
  <module_tree>
    <cpg model="phase">
      <param name="a_r" value="20"/>
      <param name="a_x" value="20"/>
    </cpg>
    <module id="s0">
      <pose x="0" y="0" z="0.056" roll="0" pitch="0" yaw="0"/>
      <joints j0="0" j1="0" j2="0"/>
      <neuron_list>
        <neuron id="s0.j0" joint="0" sign="1" servo_offset="0">
          <param name="amplitude" value="30" open="true" min="0" max="60" share="amplitude"/>
          <param name="frequency" value="0.5" open="true" min="0.1" max="1" share="frequency"/>
          <param name="offset" value="0"/>
        </neuron>
        <neuron id="s0.j2" joint="2" sign="1" servo_offset="0">
          <param name="amplitude" value="30" open="true" min="0" max="60" share="amplitude"/>
          <param name="frequency" value="0.5" open="true" min="0.1" max="1" share="frequency"/>
          <param name="offset" value="0"/>
          <link from="s0.j0">
            <param name="phase_bias" value="60" open="true" min="-180" max="180" share="wave_bias"/>
            <param name="weight" value="1"/>
          </link>
        </neuron>
      </neuron_list>
      <module id="s1">
        <connection parent_face="B+x" face="A-x" rotation="90"/>
        <joints j0="0" j1="0" j2="0"/>
        <neuron_list>
          <neuron id="s1.j0" joint="0" sign="1" servo_offset="0">
            <param name="amplitude" value="30" open="true" min="0" max="60" share="amplitude"/>
            <param name="frequency" value="0.5" open="true" min="0.1" max="1" share="frequency"/>
            <param name="offset" value="0"/>
            <link from="s0.j2">
              <param name="phase_bias" value="60" open="true" min="-180" max="180" share="wave_bias"/>
              <param name="weight" value="1"/>
            </link>
          </neuron>
          <neuron id="s1.j2" joint="2" sign="1" servo_offset="0">
            <param name="amplitude" value="30" open="true" min="0" max="60" share="amplitude"/>
            <param name="frequency" value="0.5" open="true" min="0.1" max="1" share="frequency"/>
            <param name="offset" value="0"/>
            <link from="s1.j0">
              <param name="phase_bias" value="60" open="true" min="-180" max="180" share="wave_bias"/>
              <param name="weight" value="1"/>
            </link>
          </neuron>
        </neuron_list>
        <module id="s2">
          <connection parent_face="B+x" face="A-x" rotation="0"/>
          <joints j0="0" j1="0" j2="0"/>
          <neuron_list>
            <neuron id="s2.j0" joint="0" sign="1" servo_offset="0">
              <param name="amplitude" value="30" open="true" min="0" max="60" share="amplitude"/>
              <param name="frequency" value="0.5" open="true" min="0.1" max="1" share="frequency"/>
              <param name="offset" value="0"/>
              <link from="s1.j2">
                <param name="phase_bias" value="60" open="true" min="-180" max="180" share="wave_bias"/>
                <param name="weight" value="1"/>
              </link>
            </neuron>
            <neuron id="s2.j2" joint="2" sign="1" servo_offset="0">
              <param name="amplitude" value="30" open="true" min="0" max="60" share="amplitude"/>
              <param name="frequency" value="0.5" open="true" min="0.1" max="1" share="frequency"/>
              <param name="offset" value="0"/>
              <link from="s2.j0">
                <param name="phase_bias" value="60" open="true" min="-180" max="180" share="wave_bias"/>
                <param name="weight" value="1"/>
              </link>
            </neuron>
          </neuron_list>
          <module id="s3">
            <connection parent_face="B+x" face="A-x" rotation="90"/>
            <joints j0="0" j1="0" j2="0"/>
            <neuron_list>
              <neuron id="s3.j0" joint="0" sign="1" servo_offset="0">
                <param name="amplitude" value="30" open="true" min="0" max="60" share="amplitude"/>
                <param name="frequency" value="0.5" open="true" min="0.1" max="1" share="frequency"/>
                <param name="offset" value="0"/>
                <link from="s2.j2">
                  <param name="phase_bias" value="60" open="true" min="-180" max="180" share="wave_bias"/>
                  <param name="weight" value="1"/>
                </link>
              </neuron>
              <neuron id="s3.j2" joint="2" sign="1" servo_offset="0">
                <param name="amplitude" value="30" open="true" min="0" max="60" share="amplitude"/>
                <param name="frequency" value="0.5" open="true" min="0.1" max="1" share="frequency"/>
                <param name="offset" value="0"/>
                <link from="s3.j0">
                  <param name="phase_bias" value="60" open="true" min="-180" max="180" share="wave_bias"/>
                  <param name="weight" value="1"/>
                </link>
              </neuron>
            </neuron_list>
            <module id="s4">
              <connection parent_face="B+x" face="A-x" rotation="0"/>
              <joints j0="0" j1="0" j2="0"/>
              <neuron_list>
                <neuron id="s4.j0" joint="0" sign="1" servo_offset="0">
                  <param name="amplitude" value="30" open="true" min="0" max="60" share="amplitude"/>
                  <param name="frequency" value="0.5" open="true" min="0.1" max="1" share="frequency"/>
                  <param name="offset" value="0"/>
                  <link from="s3.j2">
                    <param name="phase_bias" value="60" open="true" min="-180" max="180" share="wave_bias"/>
                    <param name="weight" value="1"/>
                  </link>
                </neuron>
                <neuron id="s4.j2" joint="2" sign="1" servo_offset="0">
                  <param name="amplitude" value="30" open="true" min="0" max="60" share="amplitude"/>
                  <param name="frequency" value="0.5" open="true" min="0.1" max="1" share="frequency"/>
                  <param name="offset" value="0"/>
                  <link from="s4.j0">
                    <param name="phase_bias" value="60" open="true" min="-180" max="180" share="wave_bias"/>
                    <param name="weight" value="1"/>
                  </link>
                </neuron>
              </neuron_list>
            </module>
          </module>
        </module>
      </module>
    </module>
  </module_tree>
  <parameter>
    <simulation duration="30" time_step="0.001" control_step="0.01" settle_time="0" gravity="9.81" friction="1" solver="quickstep" solver_iterations="40" idle_joints="servo" contact_stiffness="100000" contact_damping="750" trials="1"/>
    <servo controller="p" kp="10" ki="0" kd="0" max_speed="2.618" max_torque="5"/>
  </parameter>
  <optimizer algorithm="pso" seed="1" iterations="30"/>
</roombot_config>
