// Typed errors of the surfvol core. Every message says what is wrong and where
// (which vertex, face, line or byte), so that callers can report it as it is.
#pragma once
#include <stdexcept>
#include <string>

namespace surfvol {

// Base of all surfvol errors.
struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Arguments that violate a documented precondition: NaN coordinates, indices
// out of range, an empty mesh, arrays of the wrong size.
struct InvalidInput : Error {
  using Error::Error;
};

// A file or stream that cannot be read: missing, unknown format, corrupt.
struct ParseError : Error {
  using Error::Error;
};

// The progress callback asked to stop.
struct Cancelled : Error {
  Cancelled() : Error("cancelled by the caller") {}
};

}  // namespace surfvol
