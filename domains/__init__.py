"""domains package of taskexec."""

__all__: list[str] = []
