# Tests for core/furniture.
