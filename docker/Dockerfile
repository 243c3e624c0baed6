# agv-tentacle trainer / simulator image (Debian 12). Build from the repository root:
#   docker build -f docker/Dockerfile -t agv-tentacle .
# Not built in this project's CI: its machines run no Docker engine.
FROM debian:12
WORKDIR /src
COPY . .
RUN bash scripts/setup && bash scripts/build release && rm -rf /var/lib/apt/lists/*
ENV PATH=/src/build/bin:$PATH
ENTRYPOINT ["agv"]
CMD ["--help"]
