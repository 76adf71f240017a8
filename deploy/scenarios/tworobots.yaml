# Two robots in the lab (deploy/tworobots.launch): yellow starts at home, green at
# (1.0, 1.2) (deploy/robot-green.yaml). The person points and says "yellow robot go
# there": only yellow drives; then "green robot go home": only green drives home and
# docks. pbi-interpret addresses a robot by its name in the utterance
# (deploy/interpret-tworobots.yaml).
steps:
  - wait on yellow until idle timeout 60
  - wait on green until idle timeout 60
  - pause 1.0
  - right PTI at 1.5 -1.0 hold 1.5 saying "yellow robot go there" after 0.6
  - wait on yellow until moving timeout 10
  - wait on yellow until idle timeout 60
  - pause 1.0
  - say "green robot go home"
  - wait on green until moving timeout 10
  - wait on green until idle timeout 60
  - pause 1.0
