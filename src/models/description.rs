//! modelDescription.xml, generated from a model's variable table.
