# Tests for core/nav.
