// Output files appear whole or not at all (core/file_io.h); eval's code names them here.
#pragma once

#include "core/file_io.h"

namespace binpick::eval {

using core::ReadFileOrThrow;
using core::WriteFileAtomically;

}  // namespace binpick::eval
