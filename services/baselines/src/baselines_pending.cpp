// TEMPORARY: placeholders until the baselines land (issue 5); they report, never pretend.
#include "gtamp/baselines/baselines.hpp"

namespace gtamp {

SearchResult plan_ap1(const Scene&, const proto::PredicateTable&, const SearchOptions&) {
  SearchResult r;
  r.message = "baseline ap1 is not built yet";
  return r;
}

SearchResult plan_ap2(const Scene&, const proto::PredicateTable&, const SearchOptions&) {
  SearchResult r;
  r.message = "baseline ap2 is not built yet";
  return r;
}

}  // namespace gtamp
