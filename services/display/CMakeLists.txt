# pbi-display: the web GUI (thesis 3.4). The TypeScript front end in web/ is compiled by
# the npm-installed tsc (deploy/install-deps.sh runs npm ci there) and embedded into the
# binary with index.html and style.css.
find_package(spdlog REQUIRED)
set(web_src ${CMAKE_CURRENT_SOURCE_DIR}/web)
set(web_out ${CMAKE_CURRENT_BINARY_DIR}/web)
set(tsc ${web_src}/node_modules/typescript/bin/tsc)
if(NOT EXISTS ${tsc})
  message(FATAL_ERROR "pbi-display: ${tsc} is missing; run deploy/install-deps.sh (npm ci in services/display/web)")
endif()
find_program(NODE_EXECUTABLE node REQUIRED)
file(GLOB web_ts CONFIGURE_DEPENDS ${web_src}/src/*.ts)
add_custom_command(OUTPUT ${web_out}/app.js
  COMMAND ${NODE_EXECUTABLE} ${tsc} -p ${web_src}/tsconfig.json --outDir ${web_out}
  DEPENDS ${web_ts} ${web_src}/tsconfig.json ${web_src}/package-lock.json
  COMMENT "pbi-display: compiling the front end (tsc)" VERBATIM)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/assets.cpp
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/assets.cpp
          "-DFILES=/index.html=${web_src}/index.html;/style.css=${web_src}/style.css;/app.js=${web_out}/app.js"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  DEPENDS ${web_out}/app.js ${web_src}/index.html ${web_src}/style.css ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  COMMENT "pbi-display: embedding the page" VERBATIM)

# The logic without DDS, linked by the unit tests and the benchmark.
add_library(pbi_display_core STATIC display.cpp ghost.cpp)
target_include_directories(pbi_display_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pbi_display_core PUBLIC pbi::web pbi::robot pbi::idl)
pbi_warnings(pbi_display_core)

pbi_executable(pbi-display SOURCES main.cpp bus_adapter.cpp ${CMAKE_CURRENT_BINARY_DIR}/assets.cpp
  DEPS pbi_display_core pbi::bus pbi::app CLI11::CLI11 spdlog::spdlog)
target_include_directories(pbi-display PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
