// The key reference of cases/README.md, generated from the declarations (key_table.hpp): one
// Markdown table per section (a scene table, a material model, the effects), each between the
// markers `<!-- keys: SECTION -->` and `<!-- end keys -->`, so that the prose around them stays
// hand-written and the tables cannot drift from what the reader accepts.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace iksph {

// (section, Markdown table) in the reference's order.
std::vector<std::pair<std::string, std::string>> key_reference_sections();

// The text with every marked section replaced by its generated table. `stale` receives the
// sections whose text differed, `missing` those the text has no markers for.
std::string with_key_reference(const std::string& text, std::vector<std::string>& stale,
                               std::vector<std::string>& missing);

}  // namespace iksph
