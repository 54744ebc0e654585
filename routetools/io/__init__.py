"""File formats at the edge: documents in, model records out, and atomic writers."""
