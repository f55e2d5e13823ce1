// SPDX-License-Identifier: Apache-2.0 — testing/cohort/slurm_e2e_test.cpp (placeholder)
#include "cohort_fixture.hpp"
