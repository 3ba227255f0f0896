#include "cuv/errors.h"

namespace cuv {

void throw_together(const std::vector<InputError>& errors) {
  if (errors.empty()) return;
  InputError first = errors.front();
  for (size_t k = 1; k < errors.size(); ++k) {
    first.also.push_back(errors[k].what());
    first.also.insert(first.also.end(), errors[k].also.begin(), errors[k].also.end());
  }
  throw first;
}

}  // namespace cuv
