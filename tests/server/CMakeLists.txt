# Tests for server.
