// Debian's CC0 furniture (package sweethome3d-furniture), opened and built
// into the studio's furniture library once per test binary, for the tests
// that need real rooms. Tests skip when the package is not installed.
#ifndef SAMP_TESTS_STUDIO_CC0_LIBRARY_H_
#define SAMP_TESTS_STUDIO_CC0_LIBRARY_H_

#include <filesystem>
#include <memory>
#include <string>

#include "core/furniture/catalog.h"
#include "core/furniture/seats.h"
#include "gtest/gtest.h"

namespace samp::studio::testing {

struct Cc0Library {
  std::unique_ptr<furniture::Catalog> catalog;
  furniture::FurnitureLibrary library;
};

// nullptr when the package is not installed; a failure to open or build an
// installed library fails the calling test. Built on first use, kept for the
// process (suites share it).
inline const Cc0Library* LoadCc0Library() {
  static const Cc0Library* loaded = []() -> const Cc0Library* {
    if (!std::filesystem::exists(std::string(furniture::kDefaultCc0Library))) return nullptr;
    absl::StatusOr<std::unique_ptr<furniture::Catalog>> catalog =
        furniture::Catalog::Open(std::string(furniture::kDefaultCc0Library));
    EXPECT_TRUE(catalog.ok()) << catalog.status();
    if (!catalog.ok()) return nullptr;
    absl::StatusOr<furniture::FurnitureLibrary> library =
        furniture::BuildFurnitureLibrary(**catalog);
    EXPECT_TRUE(library.ok()) << library.status();
    if (!library.ok()) return nullptr;
    return new Cc0Library{*std::move(catalog), *std::move(library)};
  }();
  return loaded;
}

}  // namespace samp::studio::testing

#endif  // SAMP_TESTS_STUDIO_CC0_LIBRARY_H_
