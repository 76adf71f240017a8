# idl/gen_json.py's generated checks (first_non_finite), without DDS.
pbi_test(idl_finite_test SOURCES finite_test.cpp DEPS pbi::idl LABELS unit)
