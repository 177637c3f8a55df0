"""Hierarchical statecharts with data flow: the model, its interpreter, loaders and renderers."""

__all__: list[str] = []
