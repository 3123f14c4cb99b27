# Tests for deploy.
