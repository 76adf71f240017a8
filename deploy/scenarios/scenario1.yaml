# Thesis scenario 1 (Figure 25), as the main job's simulated person performs it: teach
# program one by pointing and speaking, execute it, take over with a waive when the robot
# meets an obstacle, and let the program resume; then start it again by hand, and accept
# the system's suggestion to finish it (thesis 6.2).
steps:
  - wait until idle timeout 60
  - pause 1.0
  - say "program one"
  - right PTI at 1.5 -0.5 hold 1.5 saying "go there" after 0.6
  - wait until moving timeout 10
  - wait until idle timeout 60
  - right PTI at 3.2 0.2 hold 1.5 saying "go there" after 0.6
  - wait until moving timeout 10
  - wait until idle timeout 60
  - say "complete"
  - pause 1.0
  - say "go home"
  - wait until moving timeout 10
  - wait until idle timeout 60
  - say "execute program one"
  - wait until running one timeout 15
  # On its way to the second point the robot meets a box its map does not know ...
  - wait until near 1.5 -0.5 0.5 timeout 60
  - place box 2.25 -0.45 2.55 0.2 as crate
  - wait until bumper timeout 60
  # ... the person waves it back (a Move, medium priority, preempts the program) ...
  - right WVB for 2.5
  # ... and when the waving stops the program resumes and drives around the box.
  - wait until idle timeout 120
  - pause 2.0
  # Later the person starts program one again by hand: the system recognises it from the
  # robot's path (a model of the execution above) and offers the rest; "yes" runs it.
  - say "go home"
  - wait until moving timeout 10
  - wait until idle timeout 60
  - right PTI at 1.5 -0.5 hold 1.5 saying "go there" after 0.6
  - wait until moving timeout 10
  - wait until idle timeout 60
  - right PTI at 1.9 0.55 hold 1.5 saying "go there" after 0.6
  - wait until suggestion timeout 40
  - pause 1.0
  - say "yes"
  - wait until moving timeout 15
  - wait until idle timeout 60
  - pause 2.0
