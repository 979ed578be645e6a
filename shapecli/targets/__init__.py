"""Grasp targets: objects and the grasps wanted on them, turned into contact families."""

__all__: list[str] = []
