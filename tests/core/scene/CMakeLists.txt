# Tests for core/scene.
