# Thesis scenario 2 (Figure 26): teach program two, "vacuum on" and an area marked with
# both hands (each points at one of two diagonally opposite corners) + "cover this area";
# the robot sweeps it, collecting the pellets along the lower edge of the box at
# x 2.5..3.3, y 0.8..1.6 of deploy/worlds/lab.world (35 of them, 0.197 m out, at y 0.603);
# "complete". Then the program runs again, is interrupted by "stop" half-way through the
# area and is continued by executing it once more: the arbitration policy's Stop drops
# every task (deploy/arbitration-policy.yaml), and the thesis continues a program by
# re-executing it (7.2: "at any point can the user re-execute 'Program Two', interrupt
# the execution, or interactively adjust the execution").
steps:
  - wait until idle timeout 60
  - pause 1.0
  - say "program two"
  - say "vacuum on"
  - wait until vacuum on timeout 15
  # The area x 2.1..3.7, y 0.0..0.68: the left hand at the upper left corner, the right
  # at the lower right; stripes along x, the upper one's nozzle reaches y 0.68.
  - both PTI at 2.1 0.68 and 3.7 0.0 hold 1.5 saying "cover this area" after 0.6
  - wait until moving timeout 10
  - wait until idle timeout 90
  - say "complete"
  - pause 1.0
  - say "go home"
  - wait until moving timeout 10
  - wait until idle timeout 60
  - say "execute program two"
  - wait until running two timeout 15
  # Half-way along the first stripe the person stops the robot ...
  - wait until near 2.9 0.2 0.35 timeout 60
  - say "stop"
  - wait until idle timeout 15
  - pause 1.0
  # ... and lets the program go on: it runs again from where the robot stands.
  - say "execute program two"
  - wait until running two timeout 15
  - wait until idle timeout 90
  - pause 1.0
