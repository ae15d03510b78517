//! Shared helpers of the native tests.
