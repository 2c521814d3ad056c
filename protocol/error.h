// PHASE-1 BRIDGE, removed with the rest of issue 11 item 4: the protocol names of the
// one error type (base/error.h), so that code in folders not yet converted compiles
// unchanged while the tree is being restructured. Code under protocol/ spells the
// base:: names; its headers still include this one only for the unconverted callers.
#pragma once

#include "base/error.h"

namespace imc::protocol {

using base::Error;
using base::ErrorKind;
using base::Ok;
using base::Result;
using base::Status;

}  // namespace imc::protocol
