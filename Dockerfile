# ridespec: build in the Rust image, run from a slim Debian as a non-root user.
FROM rust:1.95-slim-bookworm AS build
WORKDIR /src
COPY Cargo.toml Cargo.lock ./
COPY src ./src
COPY benches ./benches
RUN cargo build --release --locked --bin ridespec

FROM debian:bookworm-slim
RUN useradd --system --no-create-home --uid 10001 --shell /usr/sbin/nologin ridespec
COPY --from=build /src/target/release/ridespec /usr/local/bin/ridespec
USER 10001:10001
ENV RIDESPEC_ADDR=0.0.0.0:8080 \
    RIDESPEC_LOG_FORMAT=json
EXPOSE 8080
ENTRYPOINT ["/usr/local/bin/ridespec"]
CMD ["serve"]
