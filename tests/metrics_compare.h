// Comparing two metric evaluations bit for bit (incremental vs from scratch, merged build vs
// a rebuild, ...).
#pragma once

#include <gtest/gtest.h>

#include "voussoir/metrics/metrics.h"

namespace voussoir::testing {

/// The counts, V̄, the six errors and the verdict of two evaluations, compared exactly.
inline void expect_same_summary(const Metrics& a, const Metrics& b) {
  EXPECT_EQ(a.definition, b.definition);
  EXPECT_EQ(a.element_count, b.element_count);
  EXPECT_EQ(a.contact_count, b.contact_count);
  EXPECT_EQ(a.mean_element_volume, b.mean_element_volume);
  EXPECT_EQ(a.errors.c_avg, b.errors.c_avg);
  EXPECT_EQ(a.errors.c_max, b.errors.c_max);
  EXPECT_EQ(a.errors.g_avg, b.errors.g_avg);
  EXPECT_EQ(a.errors.g_max, b.errors.g_max);
  EXPECT_EQ(a.errors.o_avg, b.errors.o_avg);
  EXPECT_EQ(a.errors.o_max, b.errors.o_max);
  EXPECT_EQ(a.pass.all(), b.pass.all());
}

/// Every number of two evaluations, compared exactly (the diagnostics refined_contacts /
/// exact_contacts excepted: they depend on which enclosures a cache happened to hold).
inline void expect_same_metrics(const Metrics& a, const Metrics& b) {
  expect_same_summary(a, b);
  EXPECT_EQ(a.base_edge_count, b.base_edge_count);
  ASSERT_EQ(a.contacts.size(), b.contacts.size());
  for (std::size_t i = 0; i < a.contacts.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(a.contacts[i].base_edge, b.contacts[i].base_edge);
    EXPECT_EQ(a.contacts[i].element, b.contacts[i].element);
    EXPECT_EQ(a.contacts[i].contact_deg, b.contacts[i].contact_deg);
    EXPECT_EQ(a.contacts[i].gap, b.contacts[i].gap);
    EXPECT_EQ(a.contacts[i].overlap, b.contacts[i].overlap);
  }
}

}  // namespace voussoir::testing
