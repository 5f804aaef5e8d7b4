// libFuzzer target: a `pagc profile --json` document, as `pagc profile --compare A B` and
// `--from A` read it. Reading either succeeds or throws pagc::Error; a document that reads
// survives a write/read round trip unchanged, and the compare and roofline tables of it build.
#include <cstddef>
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "base/error.h"
#include "engine/profile_compare.h"
#include "engine/profile_document.h"
#include "engine/roofline.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto j = nlohmann::json::parse(data, data + size, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return 0;
  try {
    const pagc::ProfileDocument doc = pagc::profile_from_json(j);
    const std::string text = pagc::profile_to_json(doc).dump();
    if (pagc::profile_to_json(pagc::profile_from_json(nlohmann::json::parse(text))).dump() != text) __builtin_trap();
    for (auto by : {pagc::GroupBy::Op, pagc::GroupBy::Stage, pagc::GroupBy::TopStage}) {
      (void)pagc::compare_table_markdown("t", pagc::compare_profiles(doc, doc, by), 5);
      if (doc.has_peaks) {
        const auto rows = pagc::roofline_rows(pagc::group_records(doc.dispatches, by), doc.peaks);
        (void)pagc::roofline_table_markdown("t", rows, 5);
        (void)pagc::roofline_svg("t", rows, doc.peaks);
      }
    }
    (void)pagc::describe_profile(doc);
  } catch (const pagc::Error&) {
  }
  return 0;
}
