# Tests for client.
