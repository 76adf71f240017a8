# The arbitration policy tree of pbi-arbiter (thesis 5.3, Figure 12). When a request
# arrives for a robot that is running a task, the tree is walked from `tree` down: each
# branch `test`s one feature of the new request against the running task and follows the
# case of its value (or `default`); the leaf it reaches gives the outcome, and its `rule`
# and `reason` are published on pbi/task/status as last_reason ("rule <rule>: <reason>").
# A request for an idle robot starts at once (outcome START) without the tree.
#
# Features a branch may test, and their values:
#   task           the new task's name, any word (e.g. Stop)            - needs a default
#   source         the new request's source, any word (e.g. gui)        - needs a default
#   priority       new priority against the running task's: higher | equal | lower
#   precondition   the new task's preconditions: none | met | unmet
#                  (the arbiter knows: idle, vacuum_on, vacuum_off; others are refused)
#   postcondition  new post-condition attribute against the running task's: same | different
#                  (a task's attribute is its request's postcondition, else the
#                  PrimitiveSpec.postcondition of its current primitive)
# A branch that does not name every value of its feature needs a `default`.
#
# Leaves: rule (unique name), outcome, reason (words), and for override optionally drop.
#   fifo        the new task is queued behind the running one (FIFO order)
#   preemption  the running task is suspended at its current primitive (the robot is
#               stopped) and resumes, that primitive sent again, when the new task ends
#   override    the running task is dropped; drop: all also drops the suspended and
#               queued tasks (default: running)
#   reject      the new task is refused
# When the running task ends, the most recently suspended task resumes first, then the
# queue is served in order.
#
# This tree gives Figure 11 (a higher priority task preempts a lower one, which resumes)
# and Figure 13: Goto(P1) then Goto(P2), same priority and postcondition (position), no
# preconditions: override; Goto then "go this way" (Move, direction): preemption; a
# second Goto with a precondition: fifo. Stop overrides everything at once.
version: 1
tree:
  test: task
  cases:
    Stop: {rule: stop, outcome: override, drop: all, reason: "Stop overrides everything at once"}
  default:
    test: priority
    cases:
      higher: {rule: higher-priority, outcome: preemption, reason: "higher priority preempts; the running task resumes after"}
      lower: {rule: lower-priority, outcome: fifo, reason: "lower priority waits behind the running task"}
      equal:
        test: precondition
        cases:
          none:
            test: postcondition
            cases:
              same: {rule: same-postcondition, outcome: override, reason: "same priority and postcondition, no precondition: the new task replaces the running one"}
              different: {rule: different-postcondition, outcome: preemption, reason: "same priority, different postcondition: the running task resumes after"}
          met: {rule: precondition-met, outcome: fifo, reason: "the new task has preconditions: it waits behind the running task"}
          unmet: {rule: precondition-unmet, outcome: fifo, reason: "the new task's preconditions do not hold yet: it waits behind the running task"}
