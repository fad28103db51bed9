"""Gymnasium registration: ``gymnasium.make("svc/SmartVacuum-v1", address=..., **config)``.

Importing ``svc_client`` registers the id when gymnasium is installed, so code that makes
environments by id (``gymnasium.make``, ``gymnasium.make_vec``, training libraries) finds
ours. ``make_vec`` uses ``SvcVectorEnv`` (one server handle for all copies) rather than
gymnasium's SyncVectorEnv of N single handles. No ``max_episode_steps`` is registered: the
server truncates at the configuration's ``max_steps`` and reports it in ``truncated``.
"""

from __future__ import annotations

from .spaces import HAVE_GYMNASIUM

__all__ = ["ENV_ID", "register"]

#: The id under which ``SvcEnv`` is registered.
ENV_ID = "svc/SmartVacuum-v1"


def register() -> bool:
    """Registers ``ENV_ID`` once; False when gymnasium is not installed."""
    if not HAVE_GYMNASIUM:
        return False
    import gymnasium

    if ENV_ID not in gymnasium.registry:
        gymnasium.register(id=ENV_ID, entry_point="svc_client.env:SvcEnv",
                           vector_entry_point="svc_client.vector_env:SvcVectorEnv")
    return True
