// The headers nearly every test translation unit parses (Catch2, Eigen, nlohmann/json and
// the standard library: about 3 s of a 6-15 s compile), precompiled once per build tree and
// shared by every test executable (tests/CMakeLists.txt). Tests still include what they use.
#pragma once

#include <catch2/catch.hpp>
#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>
