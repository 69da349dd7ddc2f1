// The one list of SynthOptions' fields (synth/synth_fields.h): its bounds are what
// SynthOptions::check enforces, and the corpus ranges stay inside them.
#include "synth/synth_fields.h"

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <type_traits>

#include "synth/synth_corpus.h"
#include "util/error.h"

namespace rpr {
namespace {

// Every listed number is refused just outside its bounds, with a message naming its key.
TEST(SynthFields, CheckRefusesEveryFieldOutsideItsBounds) {
  SynthOptions base;
  int checked = 0;
  visit_synth_fields(base, [&](const SynthField& field, const auto& value) {
    using T = std::decay_t<decltype(value)>;
    if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
      const SynthBounds& b = field.bounds;
      ASSERT_NE(std::string(b.text), "") << field.key << " has no bounds";
      std::vector<double> outside = {std::nan("")};
      if (std::isfinite(b.lo)) outside.push_back(b.lo_open ? b.lo : b.lo - 1);
      if (std::isfinite(b.hi)) outside.push_back(b.hi_open ? b.hi : b.hi + 1);
      for (double bad : outside) {
        if (std::is_integral_v<T> && std::isnan(bad)) continue;
        SynthOptions options = base;
        visit_synth_fields(options, [&](const SynthField& f, auto& v) {
          if constexpr (std::is_same_v<std::decay_t<decltype(v)>, T>) {
            if (std::string(f.key) == field.key) v = static_cast<T>(bad);
          }
        });
        try {
          options.check();
          ADD_FAILURE() << field.key << " = " << bad << " accepted";
        } catch (const ConfigError& e) {
          EXPECT_EQ(std::string(e.what()).rfind(std::string(field.key) + " must be ", 0), 0u)
              << e.what();
        }
        ++checked;
      }
    }
  });
  EXPECT_GE(checked, 50);
  EXPECT_NO_THROW(base.check());  // the defaults lie inside
}

TEST(SynthFields, KeysAreUniqueAndKnobsAreTheCorpusKnobs) {
  const SynthOptions options;
  std::set<std::string> keys;
  std::set<int> knobs;
  visit_synth_fields(options, [&](const SynthField& field, const auto&) {
    EXPECT_TRUE(keys.insert(field.key).second) << field.key;
    if (field.knob >= 0) {
      EXPECT_TRUE(knobs.insert(field.knob).second) << field.key;
    }
  });
  EXPECT_EQ(keys.size(), 33u);
  ASSERT_EQ(knobs.size(), 15u);
  EXPECT_EQ(*knobs.rbegin(), 14);  // positions 0..14
  EXPECT_EQ(synth_field("lights").bounds.hi, 4.0);
  EXPECT_THROW(synth_field("colour"), std::logic_error);
}

// A corpus range beyond the bounds of the field it sets is refused with the field's bounds.
TEST(SynthFields, CorpusRangesUseTheFieldBounds) {
  SynthRoomRanges ranges;
  EXPECT_NO_THROW(ranges.check());
  ranges.lights = {1, 5};
  try {
    ranges.check();
    ADD_FAILURE() << "lights up to 5 accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "ranges.lights must lie in [1, 4] (got 1, 5)");
  }
  ranges = {};
  ranges.shake_translation = {0, 0.2};
  EXPECT_THROW(ranges.check(), ConfigError);
}

}  // namespace
}  // namespace rpr
