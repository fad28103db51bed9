# A server and an agent that trains on it. The server runs the small `server` image (the
# Dockerfile's stage of that name: svc-server alone), the agent the full one.
#   docker compose -f docker/compose.yaml up --build
# More servers: scale the server service and give the agent every endpoint. Compose names the
# replicas <project>-server-<n>, the project being this file's folder, `docker`:
#   docker compose -f docker/compose.yaml up -d --scale server=3 server
#   docker compose -f docker/compose.yaml run agent svc-agent train --algo a2c --envs 48 \
#     --connect tcp://docker-server-1:5555 --connect tcp://docker-server-2:5555 \
#     --connect tcp://docker-server-3:5555 --steps 1000000 --save /results/a2c.ckpt
# tests/docker/test_compose.py checks this file and the README's copy of the example.
services:
  server:
    build:
      context: ..
      dockerfile: docker/Dockerfile
      target: server
    image: svc-server:latest
    # The server binds its own container address, named explicitly: it never listens on
    # every interface unless told to. Its Prometheus metrics are on port 9555 of the same
    # address (docs/operations.md has a scrape config).
    command:
      ["sh", "-c", "exec svc-server --bind tcp://$$(hostname -i):5555 --metrics $$(hostname -i):9555"]
    expose:
      - "5555"
      - "9555"
  agent:
    build:
      context: ..
      dockerfile: docker/Dockerfile
      target: runtime
    image: svc:latest
    depends_on:
      - server
    volumes:
      - ./results:/results
    command:
      - svc-agent
      - train
      - --algo
      - a2c
      - --connect
      - tcp://server:5555
      - --envs
      - "16"
      - --steps
      - "500000"
      - --save
      - /results/a2c.ckpt
      - --log
      - /results/a2c.csv
