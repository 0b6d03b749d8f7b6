//! jam-ros's integration tests, one binary: the node, the messages' bytes, bags and the
//! live DDS node.

mod node;
