#include "app/service_main.hpp"

#include <exception>
#include <iostream>

#include "base/error.hpp"

namespace pbi::app {

int run_service(std::string_view name, const std::function<int()>& body)
{
    try {
        return body();
    } catch (const base::ConfigError& e) {
        std::cerr << name << ": " << e.what() << '\n';
        return 2;
    } catch (const std::exception& e) {
        std::cerr << name << ": " << e.what() << '\n';
        return 1;
    }
}

}  // namespace pbi::app
