# pbi-bench-hmm: decoding speed and embedded Baum-Welch speed on a thesis-sized synthetic
# gesture corpus, with GHMM's Baum-Welch on the same data and model size as the yardstick.
pbi_executable(pbi-bench-hmm SOURCES bench_hmm.cpp DEPS pbi::hmm pbi_hmm_ghmm_bridge)
