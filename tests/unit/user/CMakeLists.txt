# pbi::user: scenario steps parsed and refused, conditions, and a short performance whose
# glove stream and microphone stream are checked sample by sample.
pbi_test(user_test SOURCES user_test.cpp DEPS pbi::user)
