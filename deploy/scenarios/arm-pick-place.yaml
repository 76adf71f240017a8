# Pick and place on the simulated arm (deploy/arm-user.yaml): teach program one
# by pointing at the table and speaking (the cup at 1.2 0.6 to the place point 0.5 -1.0),
# put the cup back by hand with the same commands outside programming mode, then say
# "execute program one": the replay carries the cup to the place point again.
steps:
  - wait until idle timeout 60
  - pause 1.0
  - say "program one"
  - right PTI at 1.2 0.6 hold 1.5 saying "go there" after 0.6
  - wait until moving timeout 10
  - wait until idle timeout 60
  - say "grab it"
  - pause 2.5
  - wait until idle timeout 30
  - right PTI at 0.5 -1.0 hold 1.5 saying "go there" after 0.6
  - wait until moving timeout 10
  - wait until idle timeout 60
  - say "let go"
  - pause 2.5
  - wait until idle timeout 30
  - say "complete"
  - pause 1.0
  # The cup back where it was, by hand (not recorded).
  - say "grab it"
  - pause 2.5
  - wait until idle timeout 30
  - right PTI at 1.2 0.6 hold 1.5 saying "go there" after 0.6
  - wait until moving timeout 10
  - wait until idle timeout 60
  - say "let go"
  - pause 2.5
  - wait until idle timeout 30
  - say "go home"
  - wait until moving timeout 10
  - wait until idle timeout 60
  # The replay.
  - say "execute program one"
  - wait until running one timeout 15
  - wait until idle timeout 90
  - pause 2.0
