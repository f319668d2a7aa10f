//! Integration tests of `lti`: oracles, properties and adversarial input.

mod adversarial;
mod oracles;
mod properties;
