# pbi-bench-latency orchestrates; pbi-latency-peer-<vendor> (the same program on each
# vendor's bus) are its ping and pong processes.
set(peers)
foreach(v fastdds cyclonedds)
  if(TARGET pbi_bus_${v})
    pbi_executable(pbi-latency-peer-${v} SOURCES latency_bench.cpp
      DEPS pbi_bus_${v} pbi::app pbi_test_support CLI11::CLI11)
    list(APPEND peers pbi-latency-peer-${v})
  endif()
endforeach()
pbi_executable(pbi-bench-latency SOURCES latency_bench.cpp DEPS pbi::bus pbi::app pbi_test_support CLI11::CLI11)
add_dependencies(pbi-bench-latency ${peers})
