fn main() {
    // hand.toml: the user's hand spec; the degree is found (stratified manipulability)
    lie_codegen::Config::new()
        .system("hand.toml")
        .compile()
        .unwrap();
}
