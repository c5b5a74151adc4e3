from typing import Any, Callable, Iterable, Optional, TypeVar

T = TypeVar("T")
U = TypeVar("U")

def map(fn: Callable[[T], U], items: Iterable[T], chunks: Optional[int] = None) -> list[U]: ...
def bch_table(m: int, k: int, format: str = "text", chunks: Optional[int] = None) -> str: ...
