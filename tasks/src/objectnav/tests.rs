//! RM-ObjectNav tests.
