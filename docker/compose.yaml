# A server and an agent that trains on it.
#   docker compose -f docker/compose.yaml up --build
# More servers: scale the server service and give the agent every endpoint, e.g.
#   docker compose -f docker/compose.yaml up --scale server=3 -d server
#   docker compose -f docker/compose.yaml run agent svc-agent train --algo a2c --envs 48 \
#     --connect tcp://docker-server-1:5555 --connect tcp://docker-server-2:5555 \
#     --connect tcp://docker-server-3:5555 --steps 1000000 --save /results/a2c.ckpt
services:
  server:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: svc:latest
    # The server binds its own container address, named explicitly: it never listens on
    # every interface unless told to.
    command: ["sh", "-c", "exec svc-server --bind tcp://$$(hostname -i):5555"]
    expose:
      - "5555"
  agent:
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
