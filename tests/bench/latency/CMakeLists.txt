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

# The floors: the same ping-pong on each vendor's own API and type support (fastddsgen,
# idlc) with nothing of PBI's bus, pbi-latency-plain-<vendor>.
set(plain_idl ${CMAKE_CURRENT_SOURCE_DIR}/plain_probe.idl)
set(plain_gen ${CMAKE_CURRENT_BINARY_DIR}/gen)
if(TARGET pbi_bus_fastdds)
  set(gen ${plain_gen}/fastdds)
  add_custom_command(
    OUTPUT ${gen}/plain_probe.cxx ${gen}/plain_probePubSubTypes.cxx
    COMMAND ${CMAKE_COMMAND} -E make_directory ${gen}
    COMMAND ${FASTDDSGEN} -replace -d ${gen} ${plain_idl} > ${plain_gen}/fastddsgen.log
    DEPENDS ${plain_idl}
    COMMENT "fastddsgen: the plain ping-pong's probe")
  # Generated code is not held to PBI's warnings.
  add_library(plain_probe_fastdds STATIC ${gen}/plain_probe.cxx ${gen}/plain_probePubSubTypes.cxx)
  target_include_directories(plain_probe_fastdds PUBLIC ${gen})
  target_link_libraries(plain_probe_fastdds PUBLIC fastrtps fastcdr)
  pbi_executable(pbi-latency-plain-fastdds SOURCES plain_peer_fastdds.cpp DEPS plain_probe_fastdds CLI11::CLI11)
  add_dependencies(pbi-bench-latency pbi-latency-plain-fastdds)
endif()
if(TARGET pbi_bus_cyclonedds)
  find_program(IDLC idlc REQUIRED)
  set(gen ${plain_gen}/cyclonedds)
  add_custom_command(
    OUTPUT ${gen}/plain_probe.c ${gen}/plain_probe.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${gen}
    COMMAND ${IDLC} -o ${gen} ${plain_idl}
    DEPENDS ${plain_idl}
    COMMENT "idlc: the plain ping-pong's probe")
  add_library(plain_probe_cyclonedds STATIC ${gen}/plain_probe.c)
  target_include_directories(plain_probe_cyclonedds PUBLIC ${gen})
  target_link_libraries(plain_probe_cyclonedds PUBLIC CycloneDDS::ddsc)
  pbi_executable(pbi-latency-plain-cyclonedds SOURCES plain_peer_cyclonedds.cpp DEPS plain_probe_cyclonedds CLI11::CLI11)
  add_dependencies(pbi-bench-latency pbi-latency-plain-cyclonedds)
endif()
