// A test fixture that fails any test during which MuJoCo printed a warning or an mjData
// recorded one.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "sim/scene/mujoco_handles.h"

namespace binpick::sim {

class NoMujocoWarnings : public ::testing::Test {
 protected:
  void SetUp() override {
    InstallMujocoHandlers();
    TakeMujocoWarnings();
  }
  void TearDown() override {
    for (const std::string& w : TakeMujocoWarnings()) ADD_FAILURE() << "MuJoCo warning: " << w;
  }
};

}  // namespace binpick::sim
