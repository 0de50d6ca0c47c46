"""A config's plain values, read by attribute like the config itself: the scene build reads some seven hundred
values, and each attribute of an OmegaConf node costs some 15 us (its node, type and interpolation checks) where a
dict's costs well under one. Resolved once (`OmegaConf.to_container(resolve=True)`: interpolations resolved,
enums kept as enums), the same values as reading the config node by node."""
from __future__ import annotations


class Plain(dict):
    """A mapping of a config node's values whose keys read as attributes (a missing one: AttributeError, as a
    struct config's ConfigAttributeError is one), read-only by attribute."""

    __slots__ = ()

    def __getattr__(self, key):
        try:
            return self[key]
        except KeyError:
            raise AttributeError(key) from None

    def __setattr__(self, key, value):
        raise AttributeError(f"{key}: a plain view of a config is not written")


def _wrap(x):
    if isinstance(x, dict):
        return Plain({k: _wrap(v) for k, v in x.items()})
    if isinstance(x, list):
        return [_wrap(v) for v in x]
    return x


def view(cfg, keys, plain=None):
    """The plain view of the `keys` (top-level groups) of `cfg` (`plain`: its whole `OmegaConf.to_container(
    resolve=True)` when the caller has it); a config OmegaConf cannot take is returned as it is."""
    if plain is None:
        from omegaconf import DictConfig, OmegaConf

        if not isinstance(cfg, DictConfig):
            return cfg
        try:
            plain = {k: OmegaConf.to_container(cfg[k], resolve=True) if isinstance(cfg[k], DictConfig) else cfg[k]
                     for k in keys}
        except Exception:  # noqa: BLE001  (e.g. a missing value: the build reads the config and says which)
            return cfg
    return Plain({k: _wrap(plain[k]) for k in keys})
