"""PPO and SAC training runs with the PointNet extractor: run directories, checkpoints, resuming.

SAC's learner and its behaviour-cloning term are in :mod:`~prosthesis_grasp.training.sac`; the
run directory, checkpoints and resuming are this module's, the same for both.

A run directory holds::

    config.yaml        the config it ran with (keyed by env id, so `train --config` re-runs it)
    contract.json      the policy's observation contract (``envs.contract``): what it observes
    args.json          the step budget, seed, vectorisation, command line, library versions
    git.json           the commit of the code (and whether tracked files differed from it)
    model.zip          the final PPO (or SAC) model
    vecnormalize.pkl   the observation / reward normalisation statistics (when used)
    checkpoints/       rl_model_<N>_steps.zip (+ rl_model_vecnormalize_<N>_steps.pkl; SAC with
                       sac.save_replay_buffer: rl_model_replay_buffer_<N>_steps.pkl of the
                       latest checkpoint)
    monitor/           <i>.monitor.csv episode logs of each env (return, length, outcome)
    tb/                TensorBoard logs
    learning_curve.png episode return and success rate against env steps
    train.json         steps done, wall time (s), steps per second
    eval/seen/         the evaluation at the end of training (see ``evaluation.evaluate``)

A run that fails to start (an env that cannot be built, an error or Ctrl-C in the warm start)
leaves no run directory behind (an empty ``--out`` folder stays empty), so a retry can use the
same ``--out``; once PPO has begun, the directory and its checkpoints stay for ``--resume``.
"""

from __future__ import annotations

import contextlib
import json
import logging
import re
import shutil
import sys
import time
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import yaml

from prosthesis_grasp.errors import ConfigError
from prosthesis_grasp.policies.loading import (
    CONTRACT_FILE,
    MODEL_FILE,
    NORM_FILE,
    PolicyNotFoundError,
    contract_for_config,
)
from prosthesis_grasp.training.config import TrainConfig, load_config
from prosthesis_grasp.training.provenance import git_info, library_versions
from prosthesis_grasp.training.vec import env_factories, make_vec_env

__all__ = [
    "RUN_FILES",
    "TrainResult",
    "build_model",
    "evaluate_run",
    "new_run_dir",
    "train",
    "write_contract",
]

logger = logging.getLogger(__name__)

#: Files every finished run directory holds.
RUN_FILES = ("config.yaml", CONTRACT_FILE, "args.json", "git.json", MODEL_FILE, "train.json")

_CHECKPOINT = re.compile(r"^rl_model_(?P<steps>\d+)_steps\.zip$")


@dataclass(frozen=True)
class TrainResult:
    """A finished run.

    Attributes:
        run_dir: the run directory.
        timesteps: env steps the model has been trained for in total.
        wall_time_s: s spent in this call's training (not counting evaluation).
    """

    run_dir: Path
    timesteps: int
    wall_time_s: float


def new_run_dir(root: Path, config: TrainConfig, seed: int) -> Path:
    """Return a fresh folder name ``<root>/<env>_s<seed>_<UTC time>`` (not created)."""
    env = re.sub(r"[^A-Za-z0-9]+", "_", config.env_id.split("/")[-1]).strip("_").lower()
    stamp = datetime.now(UTC).strftime("%Y%m%d-%H%M%S")
    path = root / f"{env}_s{seed}_{stamp}"
    suffix = 1
    while path.exists():
        suffix += 1
        path = root / f"{env}_s{seed}_{stamp}_{suffix}"
    return path


def build_model(config: TrainConfig, venv: Any, seed: int, tensorboard_log: Path | None) -> Any:
    """Return a new ``PPO`` with the config's extractor (PointNet, or SB3's flattening
    ``CombinedExtractor`` for ``mlp``) and hyperparameters."""
    from stable_baselines3 import PPO

    from prosthesis_grasp.policies.pointnet import PointNetExtractor

    policy_kwargs: dict[str, Any] = {
        "net_arch": {"pi": list(config.net_arch_pi), "vf": list(config.net_arch_vf)},
        "log_std_init": config.log_std_init,
        "share_features_extractor": config.share_extractor,
    }
    if config.extractor == "pointnet":
        policy_kwargs["features_extractor_class"] = PointNetExtractor
        policy_kwargs["features_extractor_kwargs"] = {
            "point_hidden": list(config.point_hidden),
            "state_hidden": list(config.state_hidden),
        }
    return PPO(
        "MultiInputPolicy",
        venv,
        learning_rate=config.learning_rate,
        n_steps=config.n_steps,
        batch_size=config.batch_size,
        n_epochs=config.n_epochs,
        gamma=config.gamma,
        gae_lambda=config.gae_lambda,
        clip_range=config.clip_range,
        ent_coef=config.ent_coef,
        vf_coef=config.vf_coef,
        max_grad_norm=config.max_grad_norm,
        target_kl=config.target_kl,
        policy_kwargs=policy_kwargs,
        tensorboard_log=None if tensorboard_log is None else str(tensorboard_log),
        seed=seed,
        device="cpu",
        verbose=0,
    )


def _resume_point(resume: Path) -> tuple[Path, Path, Path | None]:
    """Return (run dir, model file, normalisation file or None) to resume from."""
    if resume.is_dir():
        checkpoints = sorted(
            (int(m["steps"]), p)
            for p in (resume / "checkpoints").glob("rl_model_*_steps.zip")
            if (m := _CHECKPOINT.match(p.name))
        )
        if not checkpoints:
            raise PolicyNotFoundError(
                f"cannot resume {str(resume)!r}: it holds no checkpoints/rl_model_<N>_steps.zip"
            )
        resume = checkpoints[-1][1]
    match = _CHECKPOINT.match(resume.name)
    if not resume.is_file() or match is None or resume.parent.name != "checkpoints":
        raise PolicyNotFoundError(
            f"cannot resume from {str(resume)!r}; give a run directory or one of its "
            "checkpoints/rl_model_<N>_steps.zip"
        )
    norm = resume.with_name(f"rl_model_vecnormalize_{match['steps']}_steps.pkl")
    return resume.parent.parent, resume, norm if norm.is_file() else None


def _write_json(path: Path, data: Any) -> None:
    path.write_text(json.dumps(data, indent=2, sort_keys=True) + "\n", encoding="utf-8")


@dataclass(frozen=True)
class _FreshRunDir:
    """A new run directory, and what to remove should the run fail to start.

    Attributes:
        path: the run directory.
        created: the outermost folder this run created (``path`` or a missing parent of it);
            ``None`` when ``path`` existed (empty) before.
    """

    path: Path
    created: Path | None

    @classmethod
    def create(cls, path: Path) -> _FreshRunDir:
        """Make ``path`` (which must not exist, or be an empty folder).

        Raises:
            ConfigError: ``path`` is a file or a folder that is not empty.
        """
        if path.exists() and not path.is_dir():
            raise ConfigError(f"run directory {str(path)!r} is a file; give a folder as --out")
        if path.exists() and any(path.iterdir()):
            raise ConfigError(
                f"run directory {str(path)!r} exists and is not empty; give a new --out or "
                "--resume it"
            )
        created: Path | None = None
        if not path.exists():
            created = path
            while not created.parent.exists():
                created = created.parent
        path.mkdir(parents=True, exist_ok=True)
        return cls(path, created)

    def discard(self) -> None:
        """Remove what the failed start wrote: the folders it created, or the contents of the
        folder that was empty."""
        logger.info("the run did not start; removing what it wrote in %s", self.path)
        if self.created is not None:
            shutil.rmtree(self.created, ignore_errors=True)
            return
        for child in self.path.iterdir():
            if child.is_dir() and not child.is_symlink():
                shutil.rmtree(child, ignore_errors=True)
            else:
                child.unlink(missing_ok=True)


def write_contract(run_dir: Path, config: TrainConfig) -> Path | None:
    """Write the observation contract of ``config``'s env to ``run_dir/contract.json``, where
    :func:`~prosthesis_grasp.policies.loading.load_policy` reads it (``None``: an env whose
    contract is unknown, nothing written)."""
    contract = contract_for_config(config)
    if contract is None:
        logger.warning(
            "no observation contract for env %s (%s observation); none written",
            config.env_id,
            config.env_kwargs.get("observation", "camera"),
        )
        return None
    return contract.save(run_dir / CONTRACT_FILE)


def _save_start(model: Any, venv: Any, config: TrainConfig, run_dir: Path) -> None:
    """Save the policy PPO starts from (and its statistics) as checkpoint 0."""
    (run_dir / "checkpoints").mkdir(parents=True, exist_ok=True)
    model.save(run_dir / "checkpoints" / "rl_model_0_steps.zip")
    if config.normalize:
        venv.save(str(run_dir / "checkpoints" / "rl_model_vecnormalize_0_steps.pkl"))


def _warm_start(model: Any, venv: Any, config: TrainConfig, run_dir: Path) -> None:
    """Imitate the config's labeller, a scripted baseline or a privileged teacher (see
    :mod:`~prosthesis_grasp.training.warmstart`); write ``warm_start.json`` and the imitation
    as checkpoint 0, against which PPO's fine-tuning is judged."""
    from prosthesis_grasp.training.labellers import BaselineLabeller, Labeller, TeacherLabeller
    from prosthesis_grasp.training.warmstart import warm_start

    labeller: Labeller
    if config.warm_start_teacher is not None:
        labeller = TeacherLabeller(config.warm_start_teacher, venv, config.env_kwargs)
    else:
        assert config.warm_start_baseline is not None
        labeller = BaselineLabeller(
            venv, config.warm_start_baseline, config.env_id, config.env_kwargs
        )
    figures = warm_start(
        model,
        venv,
        labeller,
        config.warm_start_steps,
        config.warm_start_epochs,
        config.batch_size,
        config.gamma,
        dagger_rounds=config.warm_start_dagger_rounds,
        dagger_steps=config.warm_start_dagger_steps,
        lr=config.warm_start_lr,
        fit_threads=config.warm_start_threads,
    )
    source = {"baseline": config.warm_start_baseline, "teacher": config.warm_start_teacher}
    _write_json(run_dir / "warm_start.json", {**source, **figures})
    _save_start(model, venv, config, run_dir)


def _check_sources(config: TrainConfig) -> None:
    """Refuse a run whose teacher or starting checkpoint is not there, before anything is
    written or an env is built.

    Raises:
        PolicyNotFoundError: ``warm_start_teacher`` or ``init_from`` names no file or folder.
    """
    sources = {
        "warm_start_teacher": (
            config.warm_start_teacher,
            "train the teacher first (`prosthesis-grasp train --config teacher_bc --timesteps "
            "300000 --out runs/teacher_bc`)",
        ),
        "init_from": (
            config.init_from,
            "train the stage before first (`prosthesis-grasp train --config student "
            "--timesteps T --out runs/student`)",
        ),
    }
    for name, (path, hint) in sources.items():
        if path is not None and not Path(path).exists():
            raise PolicyNotFoundError(
                f"{name} {path!r} does not exist (relative paths are from {str(Path.cwd())!r}); "
                f"{hint}, or give another with --set {name}=PATH"
            )


def _initialise(model: Any, venv: Any, config: TrainConfig, run_dir: Path) -> None:
    """Start from ``config.init_from``'s policy and statistics
    (:func:`~prosthesis_grasp.training.finetune.initialise_from`); write ``init_from.json`` and
    the start as checkpoint 0, against which the run is judged."""
    from prosthesis_grasp.training.finetune import initialise_from

    assert config.init_from is not None
    _write_json(run_dir / "init_from.json", initialise_from(model, venv, config.init_from))
    _save_start(model, venv, config, run_dir)


def train(
    config: TrainConfig,
    timesteps: int,
    seed: int,
    out: Path | None = None,
    *,
    resume: Path | None = None,
    progress_bar: bool = False,
    eval_episodes: int | None = None,
    runs_root: Path = Path("runs"),
    argv: list[str] | None = None,
    ray_address: str | None = None,
    workers: int | None = None,
    dataset: str | Path | None = None,
) -> TrainResult:
    """Train PPO (or SAC, ``algo: sac``) for ``timesteps`` env steps in total and fill a run
    directory.

    With ``ray_address`` the rollout envs run as Ray actors on that cluster
    (:class:`~prosthesis_grasp.training.cluster.RayVecEnv`, in place of the config's
    ``vec_env``) and the final evaluation's episodes as Ray tasks; the learner, the warm start,
    the checkpoints and the run directory stay on this machine, as in a local run. The backend
    is recorded in ``args.json``, not in the config, so a run may be resumed on either.

    Args:
        config: the run's config (``n_envs``, ``vec_env`` and the rest).
        timesteps: total env steps (summed over envs); PPO rounds up to whole rollouts of
            ``n_steps * n_envs``. When resuming, the total including the steps already done.
        seed: seeds PPO, torch and the envs (env ``i`` gets ``seed + i``).
        out: the run directory (must not exist or be empty); default a new one in ``runs_root``.
        resume: a run directory (its latest checkpoint) or a checkpoint ``.zip``; the run
            continues in that checkpoint's run directory and ``config`` must equal its config.
        progress_bar: show SB3's progress bar.
        eval_episodes: episodes per seed of the final evaluation on seen objects, rounded up to
            one per object; fewer than the objects evaluate that many objects once (default:
            ``config.eval_episodes``; 0 skips it).
        runs_root: where a default run directory goes.
        argv: the command line to record (default ``sys.argv``).
        ray_address: a Ray cluster to run the envs on (``local``, ``auto``, ``HOST:PORT``,
            ``ray://HOST:PORT``); ``None`` runs them here.
        workers: Ray actors holding the ``n_envs`` envs (default: the cluster's CPUs, at most
            ``n_envs``); only with ``ray_address``.
        dataset: SAC only: the recorded dataset of the behaviour-cloning term (default
            ``config.dataset``; recorded in the run's config as an absolute path).

    Raises:
        ConfigError: bad step count, an ``out`` that is a file or a non-empty folder, a config
            that differs from the resumed run's, ``workers`` without ``ray_address`` or above
            ``n_envs``, or a bad Ray address.
        PolicyNotFoundError: nothing to resume from.
        MissingExtraError: ``ray_address`` without Ray installed.
        ClusterError: the Ray cluster cannot be reached, lacks the CPUs or lost a worker.
    """
    if config.algo not in ("ppo", "sac"):
        raise ConfigError(
            f"train() runs PPO and SAC; the config's algo is {config.algo!r}, an offline "
            "learner: train it with prosthesis_grasp.training.offline.train_offline (the same "
            "`prosthesis-grasp train --config ... --dataset DIR` command)"
        )
    if dataset is not None:
        if config.algo != "sac":
            raise ConfigError(
                f"dataset {str(dataset)!r} is for SAC's behaviour-cloning term (algo: sac); "
                f"the config's algo is {config.algo!r}"
            )
        config = config.replace(dataset=str(Path(dataset).resolve()))
    if isinstance(timesteps, bool) or not isinstance(timesteps, int) or timesteps < 1:
        raise ConfigError(f"timesteps must be a positive integer; got {timesteps!r}")
    if ray_address is None:
        if workers is not None:
            raise ConfigError(
                f"workers ({workers!r}) sets the Ray actors and needs a Ray address; a local "
                "run sets its envs with n_envs and vec_env"
            )
    else:
        from prosthesis_grasp.training.cluster import check_workers, import_ray, parse_ray_address

        parse_ray_address(ray_address)
        import_ray()
        if workers is not None:
            check_workers(workers, config.n_envs, "envs (n_envs)")
    with contextlib.ExitStack() as stack:
        ray_workers: int | None = None
        if ray_address is not None:
            from prosthesis_grasp.training.cluster import ray_cluster

            ray = stack.enter_context(ray_cluster(ray_address))
            cpus = int(ray.cluster_resources().get("CPU", 1))
            ray_workers = workers if workers is not None else max(1, min(config.n_envs, cpus))
        return _train_run(
            config,
            timesteps,
            seed,
            out,
            resume=resume,
            progress_bar=progress_bar,
            eval_episodes=eval_episodes,
            runs_root=runs_root,
            argv=argv,
            ray_address=ray_address,
            ray_workers=ray_workers,
        )


def _train_run(
    config: TrainConfig,
    timesteps: int,
    seed: int,
    out: Path | None,
    *,
    resume: Path | None,
    progress_bar: bool,
    eval_episodes: int | None,
    runs_root: Path,
    argv: list[str] | None,
    ray_address: str | None,
    ray_workers: int | None,
) -> TrainResult:
    """:func:`train` once its arguments are checked (and Ray, if asked for, is connected)."""
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import CheckpointCallback
    from stable_baselines3.common.vec_env import VecNormalize

    sac: Any = None
    if config.algo == "sac":
        import prosthesis_grasp.training.sac as sac

    checkpoint = norm_checkpoint = None
    fresh: _FreshRunDir | None = None
    if resume is not None:
        run_dir, checkpoint, norm_checkpoint = _resume_point(Path(resume))
        previous = load_config(run_dir / "config.yaml")
        if previous != config:
            raise ConfigError(
                f"the config differs from that of the run being resumed ({run_dir}); resume "
                f"with `--config {run_dir / 'config.yaml'}`"
            )
    else:
        run_dir = Path(out) if out is not None else new_run_dir(runs_root, config, seed)
    torch.set_num_threads(config.torch_threads)
    args = {
        "timesteps": timesteps,
        "seed": seed,
        "n_envs": config.n_envs,
        "vec_env": "ray" if ray_address is not None else config.vec_env,
        "ray": None if ray_address is None else {"address": ray_address, "workers": ray_workers},
        "resume": None if checkpoint is None else str(checkpoint),
        "argv": list(sys.argv if argv is None else argv),
        "versions": library_versions(),
    }
    # The code's commit as the run starts (the checkout may move on while it trains).
    git = git_info()
    if resume is None:
        _check_sources(config)
        fresh = _FreshRunDir.create(run_dir)
    started = False
    try:
        if fresh is not None:
            (run_dir / "config.yaml").write_text(
                yaml.safe_dump({config.env_id: config.to_dict()}, sort_keys=False),
                encoding="utf-8",
            )
        if fresh is not None or not (run_dir / CONTRACT_FILE).is_file():
            # Beside the config from the start: the checkpoints carry it too.
            write_contract(run_dir, config)
        venv = _training_envs(
            config, run_dir / "monitor", append=checkpoint is not None, ray_workers=ray_workers
        )
        try:
            if config.normalize:
                if norm_checkpoint is not None:
                    venv = VecNormalize.load(str(norm_checkpoint), venv)
                    venv.training = True
                else:
                    venv = VecNormalize(
                        venv,
                        norm_obs=bool(config.norm_obs_keys),
                        norm_reward=config.norm_reward,
                        norm_obs_keys=list(config.norm_obs_keys) or None,
                        clip_obs=config.clip_obs,
                        gamma=config.gamma,
                    )
            if sac is not None:
                model, args["sac"] = sac.prepare_model(config, venv, seed, run_dir, checkpoint)
            elif checkpoint is not None:
                model = PPO.load(
                    checkpoint, env=venv, device="cpu", tensorboard_log=str(run_dir / "tb")
                )
            else:
                model = build_model(config, venv, seed, run_dir / "tb")
                if config.warm_start_baseline is not None or config.warm_start_teacher:
                    _warm_start(model, venv, config, run_dir)
                elif config.init_from is not None:
                    _initialise(model, venv, config, run_dir)
            if config.freeze_normalization:
                # The statistics the actor was fitted on (or resumed with) stay as they are.
                venv.training = False
            remaining = timesteps - int(model.num_timesteps)
            if remaining < 1:
                raise ConfigError(
                    f"the checkpoint {checkpoint} already holds {model.num_timesteps} steps; "
                    f"give --timesteps above that (got {timesteps})"
                )
            checkpoints: dict[str, Any] = {
                "save_freq": max(config.checkpoint_freq // config.n_envs, 1),
                "save_path": str(run_dir / "checkpoints"),
                "name_prefix": "rl_model",
                "save_vecnormalize": config.normalize,
            }
            callback: Any = (
                CheckpointCallback(**checkpoints)
                if sac is None
                else sac.checkpoint_callback(config, checkpoints)
            )
            if config.critic_warmup_steps > 0:
                from stable_baselines3.common.callbacks import CallbackList

                from prosthesis_grasp.training.finetune import CriticWarmup

                callback = CallbackList([callback, CriticWarmup(config.critic_warmup_steps)])
            # Provenance is written once the run can start: a resume that fails to start
            # leaves the run directory as it was.
            _write_json(run_dir / ("args.json" if checkpoint is None else "args_resume.json"), args)
            _write_json(run_dir / "git.json", git)
            started = True
            logger.info("training %s for %d steps in %s", config.env_id, remaining, run_dir)
            start = time.perf_counter()
            model.learn(
                total_timesteps=remaining,
                callback=callback,
                progress_bar=progress_bar,
                tb_log_name=config.algo.upper(),
                reset_num_timesteps=checkpoint is None,
                # SAC's losses (the BC term's among them) are written at every episode's end
                # (SB3's off-policy default is every fourth); PPO logs once per rollout.
                **({} if sac is None else {"log_interval": 1}),
            )
            wall = time.perf_counter() - start
            model.save(run_dir / MODEL_FILE)
            if config.normalize:
                venv.save(str(run_dir / NORM_FILE))
        finally:
            venv.close()
    except BaseException:
        if fresh is not None and not started:
            fresh.discard()
        raise
    done = int(model.num_timesteps)
    previous_wall = 0.0
    if checkpoint is not None and (run_dir / "train.json").is_file():
        previous_wall = float(json.loads((run_dir / "train.json").read_text())["wall_time_s"])
    _write_json(
        run_dir / "train.json",
        {
            "timesteps": done,
            "wall_time_s": previous_wall + wall,
            "steps_per_s_this_call": (done - (timesteps - remaining)) / wall if wall else None,
            "seed": seed,
            "algo": config.algo,
            **({} if sac is None else sac.train_figures(model)),
        },
    )
    from prosthesis_grasp.training.report import plot_learning_curve

    if any((run_dir / "monitor").glob("*.monitor.csv")):
        plot_learning_curve(run_dir / "monitor", run_dir / "learning_curve.png")
    n_eval = config.eval_episodes if eval_episodes is None else eval_episodes
    evaluate_run(run_dir, config, seed, n_eval, workers=ray_workers or 1, ray_address=ray_address)
    return TrainResult(run_dir=run_dir, timesteps=done, wall_time_s=wall)


def evaluate_run(
    run_dir: Path,
    config: TrainConfig,
    seed: int,
    episodes: int,
    *,
    workers: int = 1,
    ray_address: str | None = None,
) -> None:
    """A finished run's own check: ``episodes`` seen episodes (none when 0) into
    ``run_dir/eval/seen`` (:func:`_eval_objects` picks the objects of a short check)."""
    if episodes <= 0:
        return
    from prosthesis_grasp.training.evaluation import evaluate

    evaluate(
        run_dir / "eval" / "seen",
        policy=run_dir,
        split="seen",
        episodes=episodes,
        seeds=config.eval_seeds,
        base_seed=seed,
        objects=_eval_objects(episodes),
        workers=workers,
        ray_address=ray_address,
    )


def _training_envs(
    config: TrainConfig, monitor_dir: Path, *, append: bool, ray_workers: int | None
) -> Any:
    """The run's ``n_envs`` envs: the config's ``vec_env`` here, or ``ray_workers`` Ray actors
    (whose episode logs the driver writes to ``monitor_dir``)."""
    if ray_workers is None:
        return make_vec_env(
            config.env_id,
            config.env_kwargs,
            config.n_envs,
            config.vec_env,
            monitor_dir,
            append=append,
            variants=config.env_variants,
        )
    from prosthesis_grasp.training.cluster import RayVecEnv

    factories = env_factories(
        config.env_id, config.env_kwargs, config.n_envs, None, variants=config.env_variants
    )
    return RayVecEnv(factories, ray_workers, episode_log_dir=monitor_dir, append=append)


def _eval_objects(episodes: int) -> list[str] | None:
    """The seen objects of the final evaluation: all of them (``None``) when ``episodes``
    covers each at least once, else ``episodes`` of them spread evenly over the names in
    order, one episode each (a short run's check; the protocol's tables come from ``eval``)."""
    import numpy as np

    from prosthesis_grasp.objects import Catalog

    names = sorted(o.name for o in Catalog.load().split("instance", "seen"))
    if episodes >= len(names):
        return None
    picked = np.linspace(0, len(names) - 1, episodes).round().astype(int)
    logger.info(
        "final evaluation on %d of the %d seen objects (eval_episodes %d < one per object)",
        episodes, len(names), episodes,
    )  # fmt: skip
    return [names[i] for i in picked]
