// The page's files (web/index.html, web/style.css and the compiled web/src/app.ts),
// embedded at build time by embed.cmake so that running needs no Node.
#pragma once

#include "web/server.hpp"

pbi::web::Assets display_assets();
