#include "record/schema.hpp"

#include <record_gen/pbi_idl_text.hpp>

namespace pbi::record {

std::string_view pbi_idl_text()
{
    return {gen::kPbiIdl, gen::kPbiIdlSize};
}

}  // namespace pbi::record
