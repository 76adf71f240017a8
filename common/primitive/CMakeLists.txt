# pbi::primitive: whether a PrimitiveCall fits what a robot advertises (its capabilities
# decide). The arbiter checks a task with it before it starts; the executors check each
# command with it before they run it. No DDS in here.
pbi_library(primitive SOURCES src/validate.cpp DEPS pbi::idl)
