//! Compiles proto/signcast.proto with protox (no protoc binary) and generates prost messages
//! and tonic client/server code. Messages also derive serde so the WebSocket JSON form is the
//! protobuf schema itself (snake_case fields, oneofs as `{"variant": {...}}`).

fn main() -> Result<(), Box<dyn std::error::Error>> {
    println!("cargo:rerun-if-changed=proto/signcast.proto");
    let fds = protox::compile(["proto/signcast.proto"], ["proto"])?;
    tonic_prost_build::configure()
        .type_attribute(
            ".",
            "#[derive(serde::Serialize, serde::Deserialize)] #[serde(rename_all = \"snake_case\")]",
        )
        .message_attribute(".", "#[serde(default)]")
        .compile_fds(fds)?;
    Ok(())
}
