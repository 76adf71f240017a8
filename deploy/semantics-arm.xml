<?xml version="1.0"?>
<!--
  The semantics database for the simulated arm (kind "arm", deploy/arm.yaml),
  with the grammar deploy/speech/arm.gram. The format is deploy/semantics.xml's (read its
  header). The arm runs Goto(position), GoHome(), Move(velocity, angle, duration),
  Grasp(state open|close) and Stop(); pointing at the table is pointing at the floor
  plane z = 0, the table top's height in deploy/worlds/table.world.
-->
<semantics version="1">
  <priorities high="10" medium="5" low="3"/>

  <!-- "stop" or two closed fists: Stop(), high -->
  <rule name="stop" task="Stop" priority="high" postcondition="motion">
    <speech parse="stop"/>
    <call primitive="Stop"/>
  </rule>
  <rule name="stop_fists" task="Stop" priority="high" postcondition="motion">
    <gesture symbol="GP2"/>
    <call primitive="Stop"/>
  </rule>

  <!-- "go there" + pointing at the table: Goto(P) of the tool -->
  <rule name="goto_deictic" task="Goto" priority="medium" postcondition="position">
    <speech parse="goto_deictic"/>
    <gesture class="Point" near="this that there here" requires="target" missing="a pointing gesture"/>
    <call primitive="Goto"><point name="position" from="gesture" param="target"/></call>
  </rule>

  <!-- "grab it", "grasp", "pick up": Grasp(close); "let go", "release", "drop": Grasp(open) -->
  <rule name="grasp" task="Grasp" priority="medium" postcondition="gripper">
    <speech parse="grasp"/>
    <call primitive="Grasp"><word name="state" value="close"/></call>
  </rule>
  <rule name="release" task="Grasp" priority="medium" postcondition="gripper">
    <speech parse="release"/>
    <call primitive="Grasp"><word name="state" value="open"/></call>
  </rule>

  <!-- "move forward/back/left/right": a Cartesian jog of the tool, 5 cm/s for 2 s,
       relative to the tool's own axis -->
  <rule name="move_forward" task="Move" priority="medium" postcondition="direction">
    <speech parse="move_direction" words="forward"/>
    <call primitive="Move"><scalar name="velocity" value="0.05"/><scalar name="duration" value="2"/></call>
  </rule>
  <rule name="move_back" task="Move" priority="medium" postcondition="direction">
    <speech parse="move_direction" words="back|backward"/>
    <call primitive="Move"><scalar name="velocity" value="-0.05"/><scalar name="duration" value="2"/></call>
  </rule>
  <rule name="move_right" task="Move" priority="medium" postcondition="direction">
    <speech parse="move_direction" words="right"/>
    <call primitive="Move">
      <scalar name="velocity" value="0.05"/><scalar name="angle" value="-1.5708"/><scalar name="duration" value="2"/>
    </call>
  </rule>
  <rule name="move_left" task="Move" priority="medium" postcondition="direction">
    <speech parse="move_direction" words="left"/>
    <call primitive="Move">
      <scalar name="velocity" value="0.05"/><scalar name="angle" value="1.5708"/><scalar name="duration" value="2"/>
    </call>
  </rule>

  <!-- A waive (with or without "go"): a jog along the tool's axis at half the waive's speed,
       backwards for a beckon -->
  <rule name="move_waive_forward" task="Move" priority="medium" postcondition="direction">
    <gesture symbol="WVF"/>
    <call primitive="Move">
      <scalar name="velocity" from="gesture" param="speed" default="0.1" scale="0.5" min="0.02" max="0.2"/>
      <scalar name="duration" value="2"/>
    </call>
  </rule>
  <rule name="move_waive_backward" task="Move" priority="medium" postcondition="direction">
    <gesture symbol="WVB"/>
    <call primitive="Move">
      <scalar name="velocity" from="gesture" param="speed" default="0.1" scale="-0.5" min="-0.2" max="-0.02"/>
      <scalar name="duration" value="2"/>
    </call>
  </rule>

  <!-- "go home": GoHome() -->
  <rule name="go_home" task="GoHome" priority="medium" postcondition="position">
    <speech parse="go_home"/>
    <call primitive="GoHome"/>
  </rule>

  <!-- "program" p, "complete" p, "execute program" p: low -->
  <rule name="program" priority="low" action="start_programming">
    <speech parse="program"/>
  </rule>
  <rule name="complete" priority="low" action="finish_programming">
    <speech parse="complete"/>
  </rule>
  <rule name="execute_program" priority="low" action="execute_program">
    <speech parse="execute_program"/>
  </rule>
  <rule name="accept" priority="low" action="accept">
    <speech parse="accept"/>
  </rule>
  <rule name="decline" priority="low" action="decline">
    <speech parse="decline"/>
  </rule>
</semantics>
