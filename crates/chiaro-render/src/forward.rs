//! Services that wrap the frame's to answer a few questions their own way (a grid's
//! lights, a light's traced shadows, a photon's `trace()` calls) pass the rest on: the
//! questions every wrapper passes on, written once.

/// The `RendererServices` methods that ask the wrapped services (the field `$frame`)
/// and change nothing: options, attributes, the renderer's and textures' and rays'
/// facts, messages between shaders, spaces and printing.
macro_rules! forward_services {
    ($frame:ident) => {
        fn option(&mut self, name: &str) -> Option<chiaro_vm::Answer> {
            self.$frame.option(name)
        }

        fn attribute(&mut self, name: &str) -> Option<chiaro_vm::Answer> {
            self.$frame.attribute(name)
        }

        fn rendererinfo(&mut self, name: &str) -> Option<chiaro_vm::Answer> {
            self.$frame.rendererinfo(name)
        }

        fn textureinfo(&mut self, texture: &str, name: &str) -> Option<chiaro_vm::Answer> {
            self.$frame.textureinfo(texture, name)
        }

        fn rayinfo(&mut self, name: &str) -> Option<chiaro_vm::Answer> {
            self.$frame.rayinfo(name)
        }

        fn message(&mut self, peer: chiaro_vm::Peer, name: &str) -> Option<chiaro_vm::Answer> {
            self.$frame.message(peer, name)
        }

        fn space(&mut self, name: &str) -> Option<chiaro_math::Matrix4> {
            self.$frame.space(name)
        }

        fn print(&mut self, text: &str) {
            self.$frame.print(text)
        }
    };
}
