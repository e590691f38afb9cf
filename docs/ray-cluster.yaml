# A Ray cluster of on-premises machines for 'slosh-gym sweep' and 'slosh-gym train' (engine rllib),
# for Ray's cluster launcher (docs/scaling.md):
#   ray up docs/ray-cluster.yaml        # prerequisites, slosh-gym[ray] on every node, the shared mount, Ray
#   ray exec --tmux docs/ray-cluster.yaml "~/venv/bin/slosh-gym sweep test_tiny_lr --address auto \
#       --output ~/runs/sweep_tiny_lr --storage /shared/sweeps/sweep_tiny_lr"
#   ray attach --tmux docs/ray-cluster.yaml    # watch it; the sweep goes on when you detach or log out
#   ray down docs/ray-cluster.yaml
# Replace the upper-case placeholders with yours: the node addresses, the SSH user and key, the NFS
# export every node mounts at /shared, and TORCH_CPU_INDEX_URL, the CPU wheel index of PyTorch's own
# package index (PyPI's Linux torch is the multi-GB CUDA build). The storage: every trial trains on
# its node's disk and hands its run folder to Tune, which copies it into --storage; so --storage must
# be reachable from every node: this NFS mount, or cloud storage instead (--storage
# s3://bucket/sweeps/name, with the bucket's credentials on every node; then the mount lines can
# go). The sweep checks it before any trial starts, and that every node runs the same slosh-gym.
# Token authentication (Ray's default since 2.61): generate one token on the launching machine
# (ray get-auth-token --generate) and give every node the same one, e.g. as ~/.ray/auth_token
# through file_mounts below.
cluster_name: slosh-gym
provider:
  type: local
  head_ip: HEAD_NODE_ADDRESS
  worker_ips: [WORKER_1_ADDRESS, WORKER_2_ADDRESS, WORKER_3_ADDRESS]
auth:
  ssh_user: SSH_USER
  ssh_private_key: ~/.ssh/id_ed25519
max_workers: 3
upscaling_speed: 1.0
idle_timeout_minutes: 5
# the repository as it is on the launching machine, and the cluster's auth token, copied to every node
file_mounts:
  ~/slosh-gym: .
  ~/.ray/auth_token: ~/.ray/auth_token
rsync_exclude: [".venv*", "runs", "outputs", "**/__pycache__"]
# once per node: Python's venv module (Debian and Ubuntu ship it apart), tmux for 'ray exec --tmux',
# the NFS client and the shared mount
initialization_commands:
  - sudo apt-get update -q && sudo apt-get install -y -q python3-venv tmux nfs-common
  - sudo mkdir -p /shared && (mountpoint -q /shared || sudo mount -t nfs NFS_SERVER:/EXPORT /shared)
setup_commands:
  - test -x ~/venv/bin/python || python3 -m venv ~/venv
  - ~/venv/bin/pip install --quiet "torch==2.13.0" --index-url TORCH_CPU_INDEX_URL
  - ~/venv/bin/pip install --quiet -e "$HOME/slosh-gym[ray]"
head_start_ray_commands:
  - ~/venv/bin/ray stop
  - ~/venv/bin/ray start --head --port=6379 --include-dashboard=false --autoscaling-config=~/ray_bootstrap_config.yaml
worker_start_ray_commands:
  - ~/venv/bin/ray stop
  - ~/venv/bin/ray start --address=$RAY_HEAD_IP:6379
