# pbi-arbiter: prioritized, preemptive task execution (thesis 5.3). Every key is
# optional; units SI. `pbi-arbiter --config deploy/arbiter.yaml`.
log_level: info
policy: arbitration-policy.yaml   # the arbitration policy tree, relative to this file
heartbeat_period: 0.2             # s between ArbitrationStatus samples per robot; must be
                                  # well under the robots' deadman_timeout (1 s)
status_min_period: 0.1           # s: a change is published at once, except that a robot
status_coalesce_above: 64         # with more suspended + queued tasks than this gets at
                                  # most one status per status_min_period (bursts coalesce)
status_list_limit: 1000           # at most this many suspended / queued tasks per status
batch_limit: 256                  # requests handled before the statuses are published
# Overload: a flood of requests from a misbehaving publisher is bounded, counted
# and answered (a REJECT on pbi/task/status per source, at most one each 0.1 s). The thesis
# scenarios queue a handful of tasks and never reach these.
request_rate: 50                  # requests a second per robot and source (Stops and cancels
request_burst: 200                # aside); beyond: refused; 0: no limit
robot_request_rate: 200           # requests a second per robot from all sources together
robot_request_burst: 400          # (a flood under many source names); 0: no limit
max_pending: 256                  # suspended + queued tasks per robot beyond which a request
                                  # that would only queue is refused (not a Stop, not one above
                                  # every task of the robot); 0: no bound
inbox_requests: 2048              # ordinary requests waiting in the inbox; beyond: dropped
inbox_urgent: 1024                # Stops / cancels, and requests above every task of their
                                  # robot, waiting (each its own lane, handled first)
inbox_service: 16384              # robot statuses, capabilities and programs waiting
unknown_robot_limit: 64           # robots without capabilities that a request named, given a
                                  # REJECT status of their own; beyond, only logged (invented ids)
