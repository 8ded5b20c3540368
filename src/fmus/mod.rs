//! FMU adapters: one per FMU, each a variable table and a step joining `model` to `fmi2`.
