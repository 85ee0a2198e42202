//! Namespace-aware reading of the XML: the extension's namespace, where an element starts
//! and how messages name it ([`XmlSite`]), and one element's attributes and children read
//! with errors that name the file, the element (and its line:column) and the attribute.
//! The first layer of `urdf` above the foundations (`error`, `frames`); it knows no
//! rodchain element, only how to read one.

use nalgebra::{Isometry3, Vector3};
use roxmltree::{Document, Node};

use super::error::{list, UrdfError, XmlSite};
use super::frames::xyz_rpy_pose;

/// The extension's XML namespace, declared on `<robot>` as `xmlns:rodchain="…"`.
pub const NAMESPACE: &str = "https://rodchain.dev/urdf/1";

/// An element of the document being read, and the name of the file it came from.
#[derive(Clone, Copy)]
pub(crate) struct Element<'a, 'input> {
    pub(crate) node: Node<'a, 'input>,
    pub(crate) file: &'a str,
}

/// The attributes that name an element in messages, in order of preference.
const NAMING: [&str; 3] = ["link", "joint", "name"];

/// Where `node` starts and how it reads: `<rodchain:flexible link="rod_left">`.
pub(crate) fn site_of(node: Node<'_, '_>) -> XmlSite {
    let pos = node.document().text_pos_at(node.range().start);
    let tag = node.tag_name();
    let name = match tag.namespace() {
        Some(ns) => {
            let prefix =
                node.lookup_prefix(ns)
                    .unwrap_or(if ns == NAMESPACE { "rodchain" } else { "?" });
            format!("{prefix}:{}", tag.name())
        }
        None => tag.name().to_string(),
    };
    let key = NAMING
        .iter()
        .find_map(|a| node.attribute(*a).map(|v| format!(" {a}=\"{v}\"")))
        .unwrap_or_default();
    XmlSite {
        element: format!("<{name}{key}>"),
        line: pos.row,
        column: pos.col,
    }
}

/// The elements of [`NAMESPACE`] of `doc`, in order. They must sit directly under
/// `<robot>`, and an element written with the `rodchain` prefix but bound to another
/// namespace is an error (it would otherwise be ignored).
pub(crate) fn rodchain_elements<'a, 'input>(
    doc: &'a Document<'input>,
    file: &'a str,
) -> Result<Vec<Element<'a, 'input>>, UrdfError> {
    let root = doc.root_element();
    for node in root.descendants().filter(Node::is_element) {
        let element = Element { node, file };
        let tag = node.tag_name();
        if let Some(ns) = tag.namespace() {
            if ns != NAMESPACE && node.lookup_prefix(ns) == Some("rodchain") {
                return Err(element.error(
                    None,
                    format!("the prefix `rodchain` is bound to `{ns}`; rodchain's namespace is `{NAMESPACE}`"),
                ));
            }
        }
        let nested = node
            .parent_element()
            .is_some_and(|p| p != root && p.tag_name().namespace() != Some(NAMESPACE));
        if tag.namespace() == Some(NAMESPACE) && nested {
            return Err(element.error(None, "rodchain elements go directly under <robot>"));
        }
    }
    Ok(root
        .children()
        .filter(|n| n.is_element() && n.tag_name().namespace() == Some(NAMESPACE))
        .map(|node| Element { node, file })
        .collect())
}

/// The site of the first `<tag name="…">` directly under `<robot>` (for messages about
/// URDF links and joints), or of `<robot>` itself.
pub(crate) fn urdf_site(doc: &Document<'_>, tag: &str, name: &str) -> XmlSite {
    let root = doc.root_element();
    let node = root
        .children()
        .find(|n| {
            n.tag_name().namespace().is_none()
                && n.tag_name().name() == tag
                && n.attribute("name") == Some(name)
        })
        .unwrap_or(root);
    site_of(node)
}

impl<'a, 'input> Element<'a, 'input> {
    /// This element's site.
    pub(crate) fn site(&self) -> XmlSite {
        site_of(self.node)
    }

    /// An [`UrdfError::Invalid`] at this element, for `attribute` if given.
    pub(crate) fn error(&self, attribute: Option<&str>, message: impl Into<String>) -> UrdfError {
        UrdfError::invalid(self.file, &self.site(), attribute, message)
    }

    /// Rejects attributes (without a namespace) that are not in `allowed`: a typo is never
    /// silently ignored.
    pub(crate) fn check_attributes(&self, allowed: &[&str]) -> Result<(), UrdfError> {
        for a in self.node.attributes() {
            if a.namespace().is_none() && !allowed.contains(&a.name()) {
                return Err(self.error(
                    Some(a.name()),
                    format!("unknown attribute; expected one of {}", list(allowed)),
                ));
            }
        }
        Ok(())
    }

    /// The child elements, each checked to be in `namespace` (`None`: plain URDF elements)
    /// and named in `allowed`, at most once each.
    pub(crate) fn children(
        &self,
        allowed: &[&str],
        namespace: Option<&str>,
    ) -> Result<Vec<Element<'a, 'input>>, UrdfError> {
        let prefix = if namespace.is_some() { "rodchain:" } else { "" };
        let mut out: Vec<Element<'a, 'input>> = Vec::new();
        for node in self.node.children().filter(Node::is_element) {
            let child = Element {
                node,
                file: self.file,
            };
            let tag = node.tag_name();
            if tag.namespace() != namespace || !allowed.contains(&tag.name()) {
                let names: Vec<String> = allowed.iter().map(|n| format!("<{prefix}{n}>")).collect();
                return Err(child.error(
                    None,
                    format!(
                        "unexpected element inside {}; expected {}",
                        self.site().element,
                        list(&names)
                    ),
                ));
            }
            if out.iter().any(|c| c.node.tag_name() == tag) {
                return Err(child.error(
                    None,
                    format!(
                        "a second <{prefix}{}> inside {}; give one",
                        tag.name(),
                        self.site().element
                    ),
                ));
            }
            out.push(child);
        }
        Ok(out)
    }

    /// The child element named `name` among `children`, if present.
    pub(crate) fn find<'c>(
        children: &'c [Element<'a, 'input>],
        name: &str,
    ) -> Option<&'c Element<'a, 'input>> {
        children.iter().find(|c| c.node.tag_name().name() == name)
    }

    /// The attribute's text, if present.
    pub(crate) fn text(&self, name: &str) -> Option<&'a str> {
        self.node.attribute(name)
    }

    /// The attribute's text; an error if it is missing.
    pub(crate) fn required(&self, name: &str) -> Result<&'a str, UrdfError> {
        self.text(name)
            .ok_or_else(|| self.error(Some(name), "is required"))
    }

    /// A finite number satisfying `ok` (described by `what`, e.g. "a positive number").
    fn number_where(
        &self,
        name: &str,
        what: &str,
        ok: impl Fn(f64) -> bool,
    ) -> Result<Option<f64>, UrdfError> {
        let Some(text) = self.text(name) else {
            return Ok(None);
        };
        match text.trim().parse::<f64>() {
            Ok(v) if v.is_finite() && ok(v) => Ok(Some(v)),
            _ => Err(self.error(Some(name), format!("expected {what}, got `{text}`"))),
        }
    }

    /// A finite number.
    pub(crate) fn number(&self, name: &str) -> Result<Option<f64>, UrdfError> {
        self.number_where(name, "a finite number", |_| true)
    }

    /// A finite number > 0.
    pub(crate) fn positive(&self, name: &str) -> Result<Option<f64>, UrdfError> {
        self.number_where(name, "a positive number", |v| v > 0.0)
    }

    /// A finite number ≥ 0.
    pub(crate) fn non_negative(&self, name: &str) -> Result<Option<f64>, UrdfError> {
        self.number_where(name, "a non-negative number", |v| v >= 0.0)
    }

    /// A whole number ≥ 1.
    pub(crate) fn count(&self, name: &str) -> Result<Option<usize>, UrdfError> {
        let Some(text) = self.text(name) else {
            return Ok(None);
        };
        match text.trim().parse::<usize>() {
            Ok(n) if n >= 1 => Ok(Some(n)),
            _ => Err(self.error(
                Some(name),
                format!("expected a whole number ≥ 1, got `{text}`"),
            )),
        }
    }

    /// `true` or `false` (also `1` or `0`).
    pub(crate) fn boolean(&self, name: &str) -> Result<Option<bool>, UrdfError> {
        match self.text(name).map(str::trim) {
            None => Ok(None),
            Some("true" | "1") => Ok(Some(true)),
            Some("false" | "0") => Ok(Some(false)),
            Some(other) => Err(self.error(
                Some(name),
                format!("expected `true` or `false`, got `{other}`"),
            )),
        }
    }

    /// Three finite numbers separated by white space.
    pub(crate) fn vec3(&self, name: &str) -> Result<Option<Vector3<f64>>, UrdfError> {
        let Some(text) = self.text(name) else {
            return Ok(None);
        };
        let values: Option<Vec<f64>> = text
            .split_whitespace()
            .map(|s| s.parse::<f64>().ok().filter(|v| v.is_finite()))
            .collect();
        match values.as_deref() {
            Some([x, y, z]) => Ok(Some(Vector3::new(*x, *y, *z))),
            _ => Err(self.error(
                Some(name),
                format!("expected three numbers separated by spaces (\"x y z\"), got `{text}`"),
            )),
        }
    }

    /// One of the named options.
    pub(crate) fn choice<T: Copy>(
        &self,
        name: &str,
        options: &[(&str, T)],
    ) -> Result<Option<T>, UrdfError> {
        let Some(text) = self.text(name) else {
            return Ok(None);
        };
        options
            .iter()
            .find(|(n, _)| *n == text.trim())
            .map(|(_, v)| Some(*v))
            .ok_or_else(|| {
                let names: Vec<&str> = options.iter().map(|(n, _)| *n).collect();
                self.error(
                    Some(name),
                    format!("expected one of {}, got `{text}`", list(&names)),
                )
            })
    }

    /// The pose given by the `xyz` and `rpy` attributes (URDF conventions; both default to 0).
    pub(crate) fn xyz_rpy(&self) -> Result<Isometry3<f64>, UrdfError> {
        let xyz = self.vec3("xyz")?.unwrap_or_else(Vector3::zeros);
        let rpy = self.vec3("rpy")?.unwrap_or_else(Vector3::zeros);
        Ok(xyz_rpy_pose(&xyz, &rpy))
    }
}
