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

# The service (config, core, ghost, bus adapter, DisplayService), linked by the unit tests,
# the fuzz harness and the benchmark. The page's assets are the executable's: the library
# takes them as an argument, so that linking it needs no front-end build.
pbi_service(display
  SOURCES src/config.cpp src/core.cpp src/ghost.cpp src/bus_adapter.cpp src/service.cpp
  DEPS pbi::web pbi::robot pbi::idl pbi::app pbi::bus
  PRIVATE_DEPS spdlog::spdlog)

pbi_executable(pbi-display SOURCES main.cpp ${CMAKE_CURRENT_BINARY_DIR}/assets.cpp
  DEPS pbi::display_service CLI11::CLI11)
target_include_directories(pbi-display PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
