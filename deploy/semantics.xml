<?xml version="1.0"?>
<!--
  The semantics database of thesis Table 5: what pbi-interpret makes of words and gestures.
  Edit freely; pbi-interpret validates it at start (an error names this file, the line and
  the rule, and the service exits 2).

  <priorities high= medium= low=/>   numbers for the levels (larger wins in the arbiter).
  <rule name= task= priority= [postcondition=] [action=]>
      name           unique; reported in Interpretation.rule
      task           TaskRequest.task
      priority       high | medium | low | a number
      postcondition  TaskRequest.postcondition (the arbiter's Override test)
      action         execute (default: the <call>s), start_programming, finish_programming,
                     execute_program (the program name is the word after "program"),
                     accept, decline (answer the open intention suggestion)
    <speech parse= [words=]/>
      parse          SpeechEvent.parse, the grammar rule (deploy/speech/commands.gram)
      words          space-separated groups that must each occur, "a|b" = either
    <gesture symbol=|class= [near=] [requires=] [missing=]/>
      symbol / class GestureEvent.symbol (GP2, PT2, WVF...) or its "class" parameter
                     (Point, Grasp, Waive, Turn, Open)
      near           with <speech>: the words it binds to; the gesture nearest in time to
                     them, within the binding window, before or after (config:
                     binding_window); absent: the whole utterance
      requires       a GestureEvent parameter it must carry (e.g. a pointing "target")
      missing        how a refusal names it: "'go there' without a pointing gesture"
      Without <speech> the rule fires on the gesture alone; with both, on the utterance
      and a gesture within the window.
    <call primitive=>            one primitive of the task, in order, with parameters:
      <scalar name= value=/>                              a number
      <scalar name= from="gesture" param= [default=] [scale=] [min=] [max=]/>
                                 a gesture parameter times scale, clamped
      <point name= from="gesture" param= [index=]/>       a POINT (index: of a POINTS)
      <word name= value=/>                                a word
  Rules are tried in file order; the first whose input matches wins, so the specific
  ("turn right") come before the general ("turn").
-->
<semantics version="1">
  <priorities high="10" medium="5" low="3"/>

  <!-- Row 1: "Stop" or two 'Closed' fists: Stop(), high -->
  <rule name="stop" task="Stop" priority="high" postcondition="motion">
    <speech parse="stop"/>
    <call primitive="Stop"/>
  </rule>
  <rule name="stop_fists" task="Stop" priority="high" postcondition="motion">
    <gesture symbol="GP2"/>
    <call primitive="Stop"/>
  </rule>

  <!-- Row 2: "Go" + "This", "That", etc. + 'Point': Goto(P) -->
  <rule name="goto_deictic" task="Goto" priority="medium" postcondition="position">
    <speech parse="goto_deictic"/>
    <gesture class="Point" near="this that there here" requires="target" missing="a pointing gesture"/>
    <call primitive="Goto"><point name="position" from="gesture" param="target"/></call>
  </rule>
  <!-- "go this way" + 'Point': towards the pointed place; a direction, so it preempts a Goto -->
  <rule name="move_deictic" task="Goto" priority="medium" postcondition="direction">
    <speech parse="move_deictic"/>
    <gesture class="Point" near="this that way" requires="target" missing="a pointing gesture"/>
    <call primitive="Goto"><point name="position" from="gesture" param="target"/></call>
  </rule>

  <!-- Row 3: "Go" or "Move" + Direction: Move(v). Right and left turn a quarter first
       (a differential drive cannot move sideways). -->
  <rule name="move_forward" task="Move" priority="medium" postcondition="direction">
    <speech parse="move_direction" words="forward"/>
    <call primitive="Move"><scalar name="velocity" value="0.3"/><scalar name="duration" value="2"/></call>
  </rule>
  <rule name="move_back" task="Move" priority="medium" postcondition="direction">
    <speech parse="move_direction" words="back|backward"/>
    <call primitive="Move"><scalar name="velocity" value="-0.2"/><scalar name="duration" value="2"/></call>
  </rule>
  <rule name="move_right" task="Move" priority="medium" postcondition="direction">
    <speech parse="move_direction" words="right"/>
    <call primitive="Turn"><scalar name="angular_velocity" value="-1.5708"/><scalar name="duration" value="1"/></call>
    <call primitive="Move"><scalar name="velocity" value="0.3"/><scalar name="duration" value="2"/></call>
  </rule>
  <rule name="move_left" task="Move" priority="medium" postcondition="direction">
    <speech parse="move_direction" words="left"/>
    <call primitive="Turn"><scalar name="angular_velocity" value="1.5708"/><scalar name="duration" value="1"/></call>
    <call primitive="Move"><scalar name="velocity" value="0.3"/><scalar name="duration" value="2"/></call>
  </rule>

  <!-- Row 4: 'Waive' or "Go" + 'Waive': Move(v), the waive's speed, backward for a beckon -->
  <rule name="move_waive_forward_voice" task="Move" priority="medium" postcondition="direction">
    <speech parse="move"/>
    <gesture symbol="WVF" missing="a waive"/>
    <call primitive="Move">
      <scalar name="velocity" from="gesture" param="speed" default="0.3" min="0.05" max="0.5"/>
      <scalar name="duration" value="2"/>
    </call>
  </rule>
  <rule name="move_waive_backward_voice" task="Move" priority="medium" postcondition="direction">
    <speech parse="move"/>
    <gesture symbol="WVB" missing="a waive"/>
    <call primitive="Move">
      <scalar name="velocity" from="gesture" param="speed" default="0.3" scale="-1" min="-0.5" max="-0.05"/>
      <scalar name="duration" value="2"/>
    </call>
  </rule>
  <rule name="move_waive_forward" task="Move" priority="medium" postcondition="direction">
    <gesture symbol="WVF"/>
    <call primitive="Move">
      <scalar name="velocity" from="gesture" param="speed" default="0.3" min="0.05" max="0.5"/>
      <scalar name="duration" value="2"/>
    </call>
  </rule>
  <rule name="move_waive_backward" task="Move" priority="medium" postcondition="direction">
    <gesture symbol="WVB"/>
    <call primitive="Move">
      <scalar name="velocity" from="gesture" param="speed" default="0.3" scale="-1" min="-0.5" max="-0.05"/>
      <scalar name="duration" value="2"/>
    </call>
  </rule>

  <!-- Row 5: "Go Home": GoHome() -->
  <rule name="go_home" task="GoHome" priority="medium" postcondition="position">
    <speech parse="go_home"/>
    <call primitive="GoHome"/>
  </rule>

  <!-- Row 6: "Vacuum" + "On" or "Off": Vacuum(On/Off) -->
  <rule name="vacuum_on" task="Vacuum" priority="medium" postcondition="vacuum">
    <speech parse="vacuum" words="on"/>
    <call primitive="Vacuum"><word name="state" value="on"/></call>
  </rule>
  <rule name="vacuum_off" task="Vacuum" priority="medium" postcondition="vacuum">
    <speech parse="vacuum" words="off"/>
    <call primitive="Vacuum"><word name="state" value="off"/></call>
  </rule>

  <!-- Row 7: "Turn" or "Turn" + direction: Turn(w), counter-clockwise unless "right";
       a turning gesture turns at its own rate -->
  <rule name="turn_right" task="Turn" priority="medium" postcondition="heading">
    <speech parse="turn" words="right"/>
    <call primitive="Turn"><scalar name="angular_velocity" value="-0.8"/><scalar name="duration" value="2"/></call>
  </rule>
  <rule name="turn" task="Turn" priority="medium" postcondition="heading">
    <speech parse="turn"/>
    <call primitive="Turn"><scalar name="angular_velocity" value="0.8"/><scalar name="duration" value="2"/></call>
  </rule>
  <rule name="turn_gesture" task="Turn" priority="medium" postcondition="heading">
    <gesture class="Turn"/>
    <call primitive="Turn">
      <scalar name="angular_velocity" from="gesture" param="rate" default="0.8" min="-2" max="2"/>
      <scalar name="duration" value="2"/>
    </call>
  </rule>

  <!-- Row 8: "Cover Area" + two 'Point's: AreaCoverage(P1, P2), the two hands' targets -->
  <rule name="cover_area" task="AreaCoverage" priority="medium" postcondition="position">
    <speech parse="cover_area"/>
    <gesture symbol="PT2" near="this that area" requires="corners" missing="two hands pointing at the corners"/>
    <call primitive="AreaCoverage">
      <point name="p0" from="gesture" param="corners" index="0"/>
      <point name="p1" from="gesture" param="corners" index="1"/>
    </call>
  </rule>

  <!-- Rows 9-11: "Program" p, "Complete" p, "Execute Program" p: low -->
  <rule name="program" priority="low" action="start_programming">
    <speech parse="program"/>
  </rule>
  <rule name="complete" priority="low" action="finish_programming">
    <speech parse="complete"/>
  </rule>
  <rule name="execute_program" priority="low" action="execute_program">
    <speech parse="execute_program"/>
  </rule>

  <!-- Answers to the intention module's suggestion -->
  <rule name="accept" priority="low" action="accept">
    <speech parse="accept"/>
  </rule>
  <rule name="decline" priority="low" action="decline">
    <speech parse="decline"/>
  </rule>
</semantics>
