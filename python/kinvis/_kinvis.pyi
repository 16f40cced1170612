"""Type stubs of kinvis._kinvis, the compiled core of the kinvis package."""

from typing import Callable, Iterator, Mapping, Optional, Sequence, Tuple, TypedDict, Union, Unpack

import numpy as np
import numpy.typing as npt

# The job options as keyword arguments (docs/python.md "Keywords"): one field per row of the
# library's option schema (kinvis.option_schema(), whose python_type is the annotation here);
# tests/python/test_keywords.py fails when a row has no field or a field no row.
OptionText = Union[str, float, Sequence[object]]
"""A text option: a str as the command line spells it, a number, or a sequence (items joined by commas)."""
RepeatedText = Union[Mapping[str, float], Sequence[str], str]
"""A repeatable option: {KEY: VALUE} or a list of KEY=VALUE texts."""

class RawVolumeKeywords(TypedDict, total=False):
    dims: OptionText
    dtype: str
    spacing: OptionText
    header_bytes: int
    endian: str

class SimulationKeywords(RawVolumeKeywords, total=False):
    particles: int
    seed: int
    speed: float
    pcd: float
    flock: float
    prefer: OptionText
    repel: float
    density: Union[bool, str]
    rules: OptionText
    parameters: RepeatedText
    lifetime: float
    flock_radius: float
    repel_radius: float
    iso: OptionText
    ptf: OptionText
    scale: float
    max_memory: OptionText
    # No job option: the world direction prefer="down" means, and a volume piece's owned box.
    down: Sequence[float]
    owned_box: Sequence[Sequence[float]]

class RenderKeywords(SimulationKeywords, total=False):
    width: int
    height: int
    warmup: int
    steps_per_frame: int
    camera: OptionText
    orbit: float
    color: OptionText
    color_smoothing: float
    particle_color: OptionText
    shape: str
    particle_size: float
    background: OptionText
    surface_color: OptionText
    gooch: bool
    view_budget: Union[bool, str]
    tf: OptionText
    volume_step: float
    volume_opacity: float
    surface_texture: str
    texture_length: float
    texture_density: float
    texture_width: float
    texture_strength: float
    texture_size: int

class InputError(ValueError):
    """Bad input: the command line's one-line message, parameters spelled as keywords."""

class Mesh:
    def __init__(self, vertices: npt.ArrayLike, faces: npt.ArrayLike) -> None: ...
    @staticmethod
    def load(path: str) -> "Mesh": ...
    @property
    def vertices(self) -> npt.NDArray[np.float32]: ...
    @property
    def faces(self) -> npt.NDArray[np.int32]: ...
    @property
    def name(self) -> str: ...
    @property
    def area(self) -> float: ...

class Volume:
    def __init__(
        self,
        array: npt.ArrayLike,
        spacing: Optional[Sequence[float]] = None,
        origin: Optional[Sequence[float]] = None,
        direction: Optional[npt.ArrayLike] = None,
    ) -> None: ...
    @staticmethod
    def load(path: str, **keywords: Unpack[RawVolumeKeywords]) -> "Volume": ...
    @property
    def values(self) -> npt.NDArray[np.float32]: ...
    @property
    def spacing(self) -> list[float]: ...
    @property
    def origin(self) -> list[float]: ...
    @property
    def shape(self) -> Tuple[int, int, int]: ...
    @property
    def value_range(self) -> Tuple[float, float]: ...
    @property
    def name(self) -> str: ...

Source = Union[Mesh, Volume, str]

class Rule:
    name: str
    enabled: bool
    @property
    def parameters(self) -> dict[str, dict[str, Union[float, str]]]: ...
    def __getattr__(self, name: str) -> float: ...
    def __setattr__(self, name: str, value: float) -> None: ...

class Rules:
    def __getitem__(self, name: str) -> Rule: ...
    def __contains__(self, name: str) -> bool: ...
    def __len__(self) -> int: ...
    def __iter__(self) -> Iterator[str]: ...
    def keys(self) -> list[str]: ...

class Simulation:
    def __init__(self, source: Source, **keywords: Unpack[SimulationKeywords]) -> None: ...
    def step(self, steps: int = 1) -> None: ...
    def with_particles(self, particles: int) -> "Simulation": ...
    @property
    def positions(self) -> npt.NDArray[np.float32]: ...
    @property
    def directions(self) -> npt.NDArray[np.float32]: ...
    @property
    def ids(self) -> npt.NDArray[np.uint32]: ...
    @property
    def ages(self) -> npt.NDArray[np.float32]: ...
    @property
    def normals(self) -> npt.NDArray[np.float32]: ...
    @property
    def curvatures(self) -> npt.NDArray[np.float32]: ...
    @property
    def gradient_magnitudes(self) -> npt.NDArray[np.float32]: ...
    @property
    def principal_directions(self) -> npt.NDArray[np.float32]: ...
    @property
    def anisotropies(self) -> npt.NDArray[np.float32]: ...
    @property
    def rules(self) -> Rules: ...
    @property
    def step_count(self) -> int: ...
    @property
    def spacing(self) -> float: ...
    speed: float
    def metrics(self, seconds: float = 0.0) -> dict[str, object]: ...
    def __len__(self) -> int: ...

def builtin(spec: str) -> Union[Mesh, Volume]: ...
def curvature(
    mesh: Mesh, method: str = "height", rings: int = 2, degree: int = 3
) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
def render(
    source: Source, frames: int = 1, *, draw_particles: bool = True, **keywords: Unpack[RenderKeywords]
) -> npt.NDArray[np.uint8]: ...
def render_video(
    source: Source,
    path: str,
    frames: int = 150,
    fps: float = 30.0,
    progress: Optional[Callable[[int, int], object]] = None,
    **keywords: Unpack[RenderKeywords],
) -> None: ...
def bake(source: Source, directory: str, **keywords: object) -> dict[str, object]: ...
def play(
    directory: str,
    path: str,
    frames: int = 0,
    fps: float = 0.0,
    progress: Optional[Callable[[int, int], object]] = None,
    width: int = 1024,
    height: int = 768,
    camera: str = "",
    orbit: float = 0.0,
    start_frame: int = 0,
    density: float = 1.0,
    tracks: bool = False,
    shape: str = "point",
    color: str = "constant",
    particle_color: Optional[Union[str, Sequence[float]]] = None,
    particle_size: float = 0.0,
    tf: Optional[str] = None,
    iso: Optional[Sequence[float]] = None,
) -> dict[str, object]: ...
def option_schema() -> list[dict[str, object]]: ...
def simulation_keywords() -> list[Tuple[str, str]]: ...
def rule_parameters() -> dict[str, dict[str, object]]: ...
def render_keywords() -> list[Tuple[str, str]]: ...
def set_threads(threads: int) -> None: ...
def set_verbosity(level: int) -> None: ...
def field_margin(scale: float = 1.0) -> int: ...

DEFAULT_SPEED_PER_DIAGONAL: float
