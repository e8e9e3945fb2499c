<?xml version="1.0" encoding="UTF-8"?>
<!DOCTYPE roombot_config PUBLIC "-//Roombots Studio//DTD Roombot Config 1//EN" "roombot_config.dtd">
<!-- A single Roombots module lying on two flat faces (A-z and B-z). Three neurons in a chain
     roll it; open parameters: amplitude (shared) and frequency (shared). -->
<roombot_config version="1" name="single">
  <module_tree>
    <cpg model="phase">
      <param name="a_r" value="20"/>
      <param name="a_x" value="20"/>
    </cpg>
    <module id="m0">
      <pose x="0" y="0" z="0.056" roll="0" pitch="0" yaw="0"/>
      <joints j0="0" j1="0" j2="0"/>
      <neuron_list>
        <neuron id="m0.j0" joint="0" sign="1" servo_offset="0">
          <param name="amplitude" value="45" open="true" min="0" max="90" share="amplitude"/>
          <param name="frequency" value="0.5" open="true" min="0.1" max="1" share="frequency"/>
          <param name="offset" value="0"/>
        </neuron>
        <neuron id="m0.j1" joint="1" sign="1" servo_offset="0">
          <param name="amplitude" value="45" open="true" min="0" max="90" share="amplitude"/>
          <param name="frequency" value="0.5" open="true" min="0.1" max="1" share="frequency"/>
          <param name="offset" value="0"/>
          <link from="m0.j0">
            <param name="phase_bias" value="90"/>
            <param name="weight" value="1"/>
          </link>
        </neuron>
        <neuron id="m0.j2" joint="2" sign="1" servo_offset="0">
          <param name="amplitude" value="45" open="true" min="0" max="90" share="amplitude"/>
          <param name="frequency" value="0.5" open="true" min="0.1" max="1" share="frequency"/>
          <param name="offset" value="0"/>
          <link from="m0.j1">
            <param name="phase_bias" value="90"/>
            <param name="weight" value="1"/>
          </link>
        </neuron>
      </neuron_list>
    </module>
  </module_tree>
  <parameter>
    <simulation duration="20" time_step="0.001" control_step="0.01" settle_time="0" gravity="9.81" friction="1" solver="quickstep" solver_iterations="40" idle_joints="servo" contact_stiffness="100000" contact_damping="750" trials="1"/>
    <servo controller="p" kp="10" ki="0" kd="0" max_speed="2.618" max_torque="5"/>
  </parameter>
  <optimizer algorithm="pso" seed="1" iterations="20"/>
</roombot_config>
