//! GP hyperparameter fitting (placeholder: being written).
