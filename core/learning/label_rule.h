#pragma once
// The daemon's label syntax, the one rule every reader of labels applies (teaching requests,
// manifests, label lists): a label is 1 or more bytes of [A-Za-z0-9_.:-]; a label list is labels
// separated by ';' (white space around each ignored), kept sorted and unique.
#include <string>
#include <string_view>
#include <vector>

#include "core/status.h"

namespace affordance::core {

bool IsLabelCharacter(char c);
// InvalidArgument naming the label when it is empty or has a byte outside the set.
Status CheckLabelSyntax(std::string_view label);
// "b; a;b" -> {"a", "b"}; empty (no error) for a field of white space only. InvalidArgument when
// the field has separators but no label, or a label breaks CheckLabelSyntax.
StatusOr<std::vector<std::string>> ParseLabelList(std::string_view field);

}  // namespace affordance::core
