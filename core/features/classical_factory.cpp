#include "core/features/classical.h"
#include "core/util/error.h"

namespace egonav::features {

std::unique_ptr<FeatureExtractor> CreateClassicalExtractor(const ExtractorOptions& options) {
  options.Check();
  if (options.type == "orb") return std::make_unique<OrbExtractor>(options);
  if (options.type == "sift") return std::make_unique<SiftExtractor>(options);
  throw Error("extractor options", "", "field 'type' names no classical extractor: \"" + options.type +
                                           "\" (orb, sift; superpoint is in features/learned)");
}

std::unique_ptr<FeatureMatcher> CreateClassicalMatcher(const MatcherOptions& options) {
  options.Check();
  if (options.type == "mnn") return std::make_unique<MnnMatcher>(options);
  throw Error("matcher options", "", "field 'type' names no classical matcher: \"" + options.type +
                                         "\" (mnn; lightglue is in features/learned)");
}

}  // namespace egonav::features
